## r = riccati_residual (A, B, Q, R, S, X, discrete)
## Residual of the algebraic Riccati equation, relative to the size of its terms:
##   continuous: Res = A'X + XA - (XB + S) R^-1 (B'X + S') + Q
##               r = ||Res||_F / (2 ||A'X||_F + ||(XB + S) R^-1 (B'X + S')||_F + ||Q||_F)
##   discrete:   Res = A'XA - X - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q
##               r = ||Res||_F / (||A'XA||_F + ||X||_F + ||(A'XB + S)(..)^-1(..)||_F + ||Q||_F)
## (S = [] means no cross term). About 1e-16 for a solution exact to rounding.
function r = riccati_residual (A, B, Q, R, S, X, discrete = false)
  if (isempty (S))
    S = zeros (rows (B), columns (B));
  endif
  if (discrete)
    T1 = A'*X*A;
    T3 = (A'*X*B + S) * ((R + B'*X*B) \ (B'*X*A + S'));
    Res = T1 - X - T3 + Q;
    scale = norm (T1, "fro") + norm (X, "fro") + norm (T3, "fro") + norm (Q, "fro");
  else
    T1 = A'*X;
    T3 = (X*B + S) * (R \ (B'*X + S'));
    Res = T1 + T1' - T3 + Q;
    scale = 2 * norm (T1, "fro") + norm (T3, "fro") + norm (Q, "fro");
  endif
  r = norm (Res, "fro") / scale;
endfunction
