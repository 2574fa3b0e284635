## write_json (path, value): write json_value (value) and a final newline to path.
function write_json (path, value)
  fid = fopen (path, "w");
  if (fid < 0)
    error ("write_json: cannot open %s", path);
  endif
  fputs (fid, json_value (value));
  fputs (fid, "\n");
  fclose (fid);
endfunction
