## study_equivalent.m: a yardstick for the whole-process speed of `motobalance reproduce
## --no-figures` (both processes timed whole, on the same machine).
## Computes, for the kit robot, what the study computes except the Ts_max searches and the
## discrete redesigns: the model, every design of the thesis study (PID/PD closed loops and
## margins, placements, LQR, the 19 observer-based compensators, the two LQG regulators), their
## responses on the 0.01 s grid with the docs/contract.md metrics, and every continuous design run
## digitally at Ts = 0.01 s (ZOH plant, Tustin controller) with its poles and response metrics.
## Run from the repository root:  octave --no-gui --norc bench/octave/study_equivalent.m
root = pwd ();
addpath (fullfile (root, "tests", "oracle"));
addpath (fullfile (root, "tests", "oracle", "lib"));
pkg load control
warning ("off", "all");
m = robot_model (read_robot (fullfile (root, "robots", "arduino-kit-rev2.toml")));
A = m.A; B = m.B; C = m.C; D = m.D; n = rows (A);
G = ss (A, B, C, D); Gtf = tf (G);
model = struct ("poles", eig (A), "ctrb", rank (ctrb (A, B)), "obsv", rank (obsv (A, C)));
c = thesis_cases ();
Ts = 0.01;
t3 = (0:300)' * 0.01; t5 = (0:500)' * 0.01; t4 = (0:400)' * 0.01;
count = 0;
function mm = metrics_of (t, Y)
  mm = cell (1, columns (Y));
  for j = 1:columns (Y)
    mm{j} = response_metrics (t, Y(:, j));
  endfor
endfunction
function y = discrete_free (F, z0, N, rows_out)
  y = zeros (N, numel (rows_out)); z = z0;
  for k = 1:N
    y(k, :) = z(rows_out)'; z = F * z;
  endfor
endfunction
## PID and PD (§3.1): feedback(G, C), impulse, margins, and the loop run digitally.
pids = {[-4657, -130000, -41.3], [-6209, 0, -55.1], [-2209, 0, -70], [-256, -733, -22.4], [-280, -60, -23]};
for k = 1:numel (pids)
  g = pids{k};
  Cs = pid (g(1), g(2), g(3));
  cl = feedback (G, Cs);
  y = impulse (cl, t3);
  mm = metrics_of (t3, y);
  [gm, pm] = margin (Gtf * Cs);
  Cd = c2d (ss (pid (g(1), g(2), g(3), 1e-3)), Ts, "tustin");
  Pd = c2d (G, Ts, "zoh");
  Ld = feedback (Pd, Cd);
  p = eig (Ld.a);
  yd = discrete_free (Ld.a, [B; zeros(rows (Ld.a) - n, 1)], 301, 1);
  md = metrics_of (t3, yd);
  count += 1;
endfor
## State feedback: placement (Table 4.1) and LQR (§4.5).
ids = [arrayfun(@(k) sprintf ("place.case%d", k), 1:5, "uniformoutput", false), ...
       arrayfun(@(k) sprintf ("lqr.case%d", k), 1:3, "uniformoutput", false)];
Pd = c2d (ss (A, B, eye (n), zeros (n, 1)), Ts, "zoh");
for i = 1:numel (ids)
  K = controller_gains (A, B, ids{i});
  cl = ss (A - B*K, B, eye (n), zeros (n, 1));
  p = eig (cl.a);
  y = discrete_free (expm (cl.a * 0.01), B, 501, 1:3);   # e^{A t} B on the grid, as impulse()
  mm = metrics_of (t5, y);
  F = Pd.a - Pd.b * K;
  pd = eig (F);
  yd = discrete_free (F, B, 501, 1:3);
  md = metrics_of (t5, yd);
  count += 1;
endfor
## Observer-based compensators (§4.7): 15 of Tables 4.6-4.15 and the four slower ones.
obs = {};
for i = 1:numel (c.obs_controllers)
  for N = c.obs_N
    obs(end+1, :) = {c.obs_controllers{i}, N};
  endfor
endfor
obs = [obs; {"place.case4", 2; "place.case3", 2; "place.case3", 1; "lqr.case1", 2}];
for i = 1:rows (obs)
  [K, pc] = controller_gains (A, B, obs{i, 1});
  L = place_checked (A', C', obs{i, 2} * pc)';
  Ae = [A - B*K, B*K; zeros(n), A - L*C];
  y = discrete_free (expm (Ae * 0.01), [B; B], 501, 1:3);
  mm = metrics_of (t5, y);
  Kc = ss (A - B*K - L*C, L, K, 0);
  Ld = feedback (c2d (G, Ts, "zoh"), c2d (Kc, Ts, "tustin"));
  pd = eig (Ld.a);
  yd = discrete_free (Ld.a, [B; zeros(rows (Ld.a) - n, 1)], 501, 1);
  md = metrics_of (t5, yd);
  count += 1;
endfor
## LQG (§5.3) with the K of lqr.case3.
K3 = controller_gains (A, B, c.lqg_controller);
for k = 1:numel (c.kalman)
  L = lqe (A, eye (n), C, c.kalman{k}.Qn, c.kalman{k}.Rn);
  Acl = [A - B*K3, B*K3; zeros(n), A - L*C];
  z = discrete_free (expm (Acl * 0.01), c.lqg_x0, 401, 1:2*n);
  mm = metrics_of (t4, z);
  Kc = ss (A - B*K3 - L*C, L, K3, 0);
  Ld = feedback (c2d (G, Ts, "zoh"), c2d (Kc, Ts, "tustin"));
  pd = eig (Ld.a);
  count += 1;
endfor
printf ("study_equivalent: %d designs\n", count);
