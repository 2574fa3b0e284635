## [K, pc] = controller_gains (A, B, id): the state-feedback gain of a thesis design
## ("place.caseN" or "lqr.caseN") and its closed-loop poles, as the observer (§4.7) and
## LQG (§5.3) designs use them: for place the desired set of Table 4.1 (K from Octave's
## place), for lqr eig(A - B K) sorted, K being Octave's lqr refined by riccati_newton.
function [K, pc] = controller_gains (A, B, id)
  c = thesis_cases ();
  tok = regexp (id, '^(place|lqr)\.case(\d)$', "tokens", "once");
  k = str2double (tok{2});
  if (strcmp (tok{1}, "place"))
    pc = c.place{k}(:);
    K = place_checked (A, B, pc);
  else
    Q = c.lqr{k}.Q; R = c.lqr{k}.R;
    [~, X] = lqr (A, B, Q, R);
    [~, K] = riccati_newton (A, B, Q, R, [], X);
    pc = sort_poles (eig (A - B*K));
  endif
endfunction
