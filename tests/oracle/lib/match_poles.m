## [a, err] = match_poles (achieved, desired): reorder achieved so that a(i) is the
## achieved pole nearest to desired(i) (greedy, each used once); err is
## norm (a - desired) / norm (desired), the relative residual reported in the data.
function [a, err] = match_poles (achieved, desired)
  achieved = achieved(:); desired = desired(:);
  a = zeros (size (desired));
  left = achieved;
  for i = 1:numel (desired)
    [~, j] = min (abs (left - desired(i)));
    a(i) = left(j);
    left(j) = [];
  endfor
  err = norm (a - desired) / norm (desired);
endfunction
