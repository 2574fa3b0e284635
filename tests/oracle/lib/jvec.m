## t = jvec (v): tag a real vector (e.g. polynomial coefficients) to be written as a flat array.
function t = jvec (v)
  t = {"#vec", v};
endfunction
