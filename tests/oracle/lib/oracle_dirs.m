## [here, root, data] = oracle_dirs (): tests/oracle, the repository root, tests/oracle/data.
function [here, root, data] = oracle_dirs ()
  here = fileparts (fileparts (mfilename ("fullpath")));
  root = fileparts (fileparts (here));
  data = fullfile (here, "data");
  if (! exist (data, "dir"))
    mkdir (data);
  endif
endfunction
