## t = jobj (k1, v1, k2, v2, ...): an object with keys in this order (keys may contain dots).
function t = jobj (varargin)
  if (mod (numel (varargin), 2) != 0)
    error ("jobj: needs key/value pairs");
  endif
  t = {"#obj", varargin};
endfunction
