## [K, info] = place_checked (A, B, p): Octave's place (SLICOT SB01BD) plus what it reports.
## info.assigned   number of eigenvalues SB01BD assigned (nap)
## info.warning    the text of SB01BD's warning, "" when none (it counts violations of
##                 its numerical stability condition norm(F) <= 100 norm(A)/norm(B))
## info.residual   relative residual of the achieved poles (match_poles)
function [K, info] = place_checked (A, B, p)
  lastwarn ("");
  [K, sl] = place (A, B, p);
  info.assigned = sl.nap;
  info.warning = lastwarn ();
  [~, info.residual] = match_poles (eig (A - B*K), p);
endfunction
