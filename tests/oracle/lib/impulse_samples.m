## [y, ye, diff] = impulse_samples (A, B, Cy, t)
## Impulse response samples of the outputs Cy (rows) of (A, B), input u, on the grid t:
##   y(:, i)  from Octave's impulse (ss (A, B, Cy(i, :), 0), t), one SISO call per output
##   ye(:, i) = Cy(i, :) expm(A t_k) B evaluated independently at every t_k
##   diff(i)  = max_k |y(k, i) - ye(k, i)|
function [y, ye, d] = impulse_samples (A, B, Cy, t)
  t = t(:);
  p = rows (Cy);
  y = zeros (numel (t), p); ye = y;
  for i = 1:p
    y(:, i) = impulse (ss (A, B, Cy(i, :), 0), t);
  endfor
  for k = 1:numel (t)
    ye(k, :) = (Cy * expm (A * t(k)) * B)';
  endfor
  d = max (abs (y - ye), [], 1);
endfunction
