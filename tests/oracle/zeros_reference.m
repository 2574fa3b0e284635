## -*- texinfo -*-
## zeros_reference ()
## Invariant zeros (Octave's zero (sys, "invariant"), SLICOT AB08ND) of systems that are not
## square, and of a square one with zeros at infinity of different orders, so that
## lti::invariant_zeros is checked beyond the single-input single-output motorcycle.
## Deterministic matrices (no random generator): a dense similarity
## T(i, j) = sin(i + 2 j) + 2 (i == j) hides the structure.
##  - wide_hidden   (n 6, p 2, m 3): an uncontrollable block with eigenvalues -1.5 +- 0.7i
##                   (input-decoupling zeros, the only zeros of a generic wide system);
##  - tall_hidden   (n 6, p 3, m 2, D != 0): an unobservable block with eigenvalues -0.4, -2.5;
##  - tall_common   (n 3, p 2, m 1): [(s+1)/((s+2)(s+3)); (s+1)/((s+3)(s+4))], zero -1;
##  - square_mixed  (n 5, p 2, m 2): a dense square system with relative degrees 1 and 2;
##  - tall_generic  (n 6, p 3, m 2): a dense tall system without zeros.
## Writes data/zeros.json: per system A, B, C, D and zeros (zero (sys, "invariant"), sorted).
function zeros_reference ()
  [here, root, data] = oracle_dirs ();
  pkg load control
  T = @(n) sin ((1:n)' + 2 * (1:n)) + 2 * eye (n);
  M = @(r, c, k) cos (k * (1:r)' + 0.7 * (1:c)) + 0.1 * k;

  sys = {};
  ## wide_hidden: A = T [A11 A12; 0 A22] T^-1, B = T [B1; 0]
  n = 6; Tm = T (n);
  A11 = [-1, 2, 0, 0; 0, -2, 1, 0; 0, 0, -3, 1; 1, 0, 0, -0.5];
  A22 = [-1.5, 0.7; -0.7, -1.5];
  Ab = [A11, M(4, 2, 1); zeros(2, 4), A22];
  Bb = [M(4, 3, 2); zeros(2, 3)];
  s.name = "wide_hidden";
  s.A = Tm * Ab / Tm; s.B = Tm * Bb; s.C = M (2, n, 3) / Tm; s.D = zeros (2, 3);
  sys{end+1} = s;
  ## tall_hidden: A = T [A11 0; A21 A22] T^-1, C = [C1 0] T^-1, D != 0
  Ab = [A11, zeros(4, 2); M(2, 4, 4), [-0.4, 0; 1, -2.5]];
  s.name = "tall_hidden";
  s.A = Tm * Ab / Tm; s.B = Tm * M (n, 2, 5); s.C = [M(3, 4, 6), zeros(3, 2)] / Tm;
  s.D = M (3, 2, 7);
  sys{end+1} = s;
  ## tall_common: partial fractions of (s+1)/((s+2)(s+3)) and (s+1)/((s+3)(s+4))
  s.name = "tall_common";
  s.A = diag ([-2, -3, -4]); s.B = [1; 1; 1]; s.C = [-1, 2, 0; 0, -2, 3]; s.D = zeros (2, 1);
  sys{end+1} = s;
  ## square_mixed: second input column orthogonal to C' so that the first Markov matrix C B has
  ## rank 1 (an infinite zero of order 2 next to one of order 1)
  n = 5; Tm = T (n);
  s.name = "square_mixed";
  s.A = Tm * diag ([-1, -2, -3, 0.5, -4]) / Tm + 0.3 * M (n, n, 8);
  s.C = M (2, n, 9);
  b1 = M (n, 1, 10); b2 = null (s.C) * [1; -2; 0.5];
  s.B = [b1, b2]; s.D = zeros (2, 2);
  sys{end+1} = s;
  ## tall_generic
  n = 6; Tm = T (n);
  s.name = "tall_generic";
  s.A = Tm * diag ([-1, -2, -3, -4, -5, -6]) / Tm; s.B = M (n, 2, 11); s.C = M (3, n, 12);
  s.D = zeros (3, 2);
  sys{end+1} = s;

  out = jobj ("schema", "motobalance.oracle.zeros/1", ...
              "provenance", provenance ("zeros_reference.m"));
  for i = 1:numel (sys)
    s = sys{i};
    z = zero (ss (s.A, s.B, s.C, s.D), "invariant");
    out{2} = [out{2}, {s.name, jobj("A", jmat (s.A), "B", jmat (s.B), "C", jmat (s.C), ...
                                    "D", jmat (s.D), "zeros", jcplx (sort_poles (z)))}];
  endfor
  write_json (fullfile (data, "zeros.json"), out);
endfunction
