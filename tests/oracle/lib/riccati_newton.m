## [X, K, change, iters] = riccati_newton (A, B, Q, R, S, X0, discrete)
## Refine a stabilizing Riccati solution X0 by Newton's method (Kleinman 1968 for
## continuous time, Hewer 1971 for discrete time), each step one Lyapunov solve:
##   continuous: K = R^-1 (B'X + S'),  (A-BK)'X + X(A-BK) + Q + K'RK - SK - K'S' = 0
##   discrete:   K = (R + B'XB)^-1 (B'XA + S'),  (A-BK)'X(A-BK) - X + Q + K'RK - SK - K'S' = 0
## Newton's method converges quadratically from a good start; we stop when the relative
## change of X is below 1e-15 or after 6 steps. change = ||X - X0||_F / ||X||_F.
function [X, K, change, iters] = riccati_newton (A, B, Q, R, S, X0, discrete = false)
  if (isempty (S))
    S = zeros (rows (B), columns (B));
  endif
  X = X0;
  for iters = 1:6
    if (discrete)
      K = (R + B'*X*B) \ (B'*X*A + S');
    else
      K = R \ (B'*X + S');
    endif
    Ak = A - B*K;
    Qk = Q + K'*R*K - S*K - K'*S';
    Qk = (Qk + Qk') / 2;
    if (discrete)
      Xn = dlyap (Ak', Qk);
    else
      Xn = lyap (Ak', Qk);
    endif
    Xn = (Xn + Xn') / 2;
    step = norm (Xn - X, "fro") / norm (Xn, "fro");
    X = Xn;
    if (step < 1e-15)
      break;
    endif
  endfor
  if (discrete)
    K = (R + B'*X*B) \ (B'*X*A + S');
  else
    K = R \ (B'*X + S');
  endif
  change = norm (X - X0, "fro") / norm (X, "fro");
endfunction
