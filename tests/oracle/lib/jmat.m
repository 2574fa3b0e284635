## t = jmat (M): tag a real matrix to be written as an array of rows.
function t = jmat (M)
  t = {"#mat", M};
endfunction
