## t = jcplx (v): tag a vector to be written as [[re, im], ...] (real vectors get im = 0).
function t = jcplx (v)
  t = {"#cplx", v};
endfunction
