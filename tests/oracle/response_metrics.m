## -*- texinfo -*-
## m = response_metrics (t, y, yf)
## The response metrics of docs/contract.md for samples y on the grid t (yf = 0 by default,
## the final value: 0 for impulse and initial-condition responses).
##   min, max        extreme sample values
##   peak_time       t of the sample with the largest |y| (the first such sample on ties)
##   settling_time   with d = |y - yf| and band = 0.02 * max(d): let k be the last sample
##                   with d(k) > band (strictly). If there is none: t(1). If k is the last
##                   sample: NaN (written as null: still outside the band at the end).
##                   Otherwise the time where the straight line from (t(k), y(k)) to
##                   (t(k+1), y(k+1)) crosses the band edge yf + s*band, s = sign(y(k) - yf):
##                     t(k) + (t(k+1) - t(k)) * (d(k) - band) / (d(k) - s*(y(k+1) - yf))
##                   i.e. the last exit of the piecewise-linear interpolant from the band
##                   (for y(k+1) on the same side of yf as y(k) this equals interpolating d).
## Extra fields, for debugging the C++ side: band, last_outside_index (0-based, or NaN).
function m = response_metrics (t, y, yf = 0)
  t = t(:); y = y(:);
  d = abs (y - yf);
  [~, ip] = max (abs (y));
  band = 0.02 * max (d);
  k = find (d > band, 1, "last");
  if (isempty (k))
    ts = t(1); k0 = NaN;
  elseif (k == numel (t))
    ts = NaN; k0 = k - 1;
  else
    s = sign (y(k) - yf);
    ts = t(k) + (t(k+1) - t(k)) * (d(k) - band) / (d(k) - s * (y(k+1) - yf));
    k0 = k - 1;
  endif
  m = jobj ("min", min (y), "max", max (y), "peak_time", t(ip), ...
            "settling_time", ts, "band", band, "last_outside_index", k0);
endfunction
