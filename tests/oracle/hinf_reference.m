## -*- texinfo -*-
## hinf_reference ()
## Reference data for the H-infinity tools: generalized plants of 1 to 20 states (continuous and
## discrete, D11 and D22 zero or not), each with Octave's hinfsyn (SLICOT SB10AD / SB10DD, the
## optimal method at the tightest gamma tolerance) and the H-infinity norm of its closed loop
## (norm (N, inf)), and the H-infinity norms of stable systems. Writes data/hinf.json.
function hinf_reference ()
  [here, root, data] = oracle_dirs ();
  pkg load control
  warning ("off", "all");
  plants = {};
  ## A scalar plant (its optimum also has a closed form: tests/unit/design/hinfsyn_test.cpp).
  plants{end+1} = tito ("scalar", 1, [1, 0], 2, [1; 0], 1, zeros (2, 2), [0; 1], [0, 1], 0, 0);
  sizes = [2, 4, 8, 12, 20];
  for k = 1:numel (sizes)
    n = sizes(k);
    randn ("state", 100 + n);
    [A, B1, B2, C1, C2] = random_plant (n);
    plants{end+1} = tito (sprintf ("c%d", n), A, B1, B2, C1, C2, zeros (2, 2), [0.1; 1], [0.2, 1], 0, 0);
    D11 = 0.3 * randn (2, 2);
    plants{end+1} = tito (sprintf ("c%d_d11", n), A, B1, B2, C1, C2, D11, [0.1; 1], [0.2, 1], 0.1, 0);
  endfor
  for n = [2, 4, 8, 12, 20]
    randn ("state", 200 + n);
    [A, B1, B2, C1, C2] = random_plant (n);
    sysc = ss (A, [B1, B2], [C1; C2], zeros (3, 3));
    sysd = c2d (sysc, 0.1, "zoh");
    plants{end+1} = tito (sprintf ("d%d", n), sysd.a, sysd.b(:, 1:2), sysd.b(:, 3), sysd.c(1:2, :), ...
                          sysd.c(3, :), zeros (2, 2), [0.1; 1], [0.2, 1], 0, 0.1);
  endfor
  entries = {};
  for k = 1:numel (plants)
    entries{end+1} = solve (plants{k});
  endfor
  ## Norms of stable systems: continuous and discrete, SISO and MIMO.
  norms = {};
  norms{end+1} = norm_entry ("oscillator", ss ([0, 1; -4, -0.08], [0; 1], [4, 0], 0));
  randn ("state", 7);
  A = randn (6); A = A - (max (real (eig (A))) + 0.5) * eye (6);
  norms{end+1} = norm_entry ("mimo6", ss (A, randn (6, 2), randn (3, 6), 0.1 * randn (3, 2)));
  norms{end+1} = norm_entry ("mimo6_d", c2d (ss (A, randn (6, 2), randn (3, 6), 0.1 * randn (3, 2)), 0.05));
  out = jobj ("schema", "motobalance.oracle.hinf/1", ...
              "provenance", provenance ("hinf_reference.m"), ...
              "plants", entries, "norms", norms);
  write_json (fullfile (data, "hinf.json"), out);
  printf ("hinf_reference: wrote %s\n", fullfile (data, "hinf.json"));
endfunction

function [A, B1, B2, C1, C2] = random_plant (n)
  ## One or two poles in the right half-plane, the rest stable.
  A = randn (n);
  A = A - (max (real (eig (A))) - 0.5) * eye (n);
  B1 = randn (n, 2); B2 = randn (n, 1);
  C1 = randn (2, n); C2 = randn (1, n);
endfunction

function p = tito (name, A, B1, B2, C1, C2, D11, D12, D21, D22, Ts)
  p.name = name; p.Ts = Ts;
  B = [B1, B2]; C = [C1; C2]; D = [D11, D12; D21, D22];
  if (Ts > 0)
    p.sys = ss (A, B, C, D, Ts);
  else
    p.sys = ss (A, B, C, D);
  endif
endfunction

function e = solve (p)
  [K, N, gam] = hinfsyn (p.sys, 1, 1, "method", "optimal", "tolgam", 1e-10);
  attained = norm (N, inf, 1e-12);
  stable = all (abs (eig (N)) < 1) * (p.Ts > 0) + all (real (eig (N)) < 0) * (p.Ts == 0);
  e = jobj ("name", p.name, "Ts", p.Ts, "nmeas", 1, "ncon", 1, ...
            "A", jmat (p.sys.a), "B", jmat (p.sys.b), "C", jmat (p.sys.c), "D", jmat (p.sys.d), ...
            "gamma_octave", gam, "closed_loop_norm_octave", attained, "closed_loop_stable_octave", stable > 0);
endfunction

function e = norm_entry (name, sys)
  [nv, fpeak] = norm (sys, inf, 1e-12);
  e = jobj ("name", name, "Ts", sys.Ts, "A", jmat (sys.a), "B", jmat (sys.b), "C", jmat (sys.c), ...
            "D", jmat (sys.d), "norm", nv, "frequency", fpeak);
endfunction
