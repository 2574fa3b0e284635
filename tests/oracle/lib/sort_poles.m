## p = sort_poles (p): column vector sorted by real part, then imaginary part.
## Real parts equal to 1e-9 relative (conjugate pairs) count as equal, so a pair is
## always listed as (re - i im, re + i im). For display and stable diffs only:
## tests should compare pole sets as multisets.
function p = sort_poles (p)
  p = p(:);
  if (isempty (p))
    return;
  endif
  s = 1e-9 * max (1, max (abs (p)));
  key = [round(real (p) / s), imag(p)];
  [~, idx] = sortrows (key);
  p = p(idx);
endfunction
