## -*- texinfo -*-
## sampled_reference ()
## Reference data for the sampled-data analysis (sim/sampled_data.hpp, design/redesign.hpp): the
## thesis's continuous designs run by a discrete controller at Ts through a zero-order hold, with
## and without one sample of computation delay, their discrete redesigns, the largest stable
## sampling period, and the sampled Kalman filter. Writes data/sampled_<robot>.json.
##
## Run:  cd tests/oracle && octave --no-gui --eval 'addpath(pwd); addpath("lib"); sampled_reference()'
##
## Independent of the C++ code: every loop is closed with Octave's own feedback() of ss objects
## (plant c2d(..., "zoh"), controller as an ss object; the delay as the system z^-1 in series with
## the controller), poles from eig of the loop's A. The convention is negative feedback,
## feedback(Gd, Cd): u[k] = r[k] - v[k], v the controller's output (v[k-1] with the delay).
function sampled_reference ()
  [here, root, data] = oracle_dirs ();
  pkg load control
  warning ("off", "all");
  c = thesis_cases ();
  Ts = c.Ts;
  scan = struct ("ts_lo", 1e-6, "ts_hi", 0.1, "grid_points", 200, "rel_tol", 1e-4, "stability_tol", 1e-9);
  pd = struct ("Kp", -2209, "Ki", 0, "Kd", -70);       # §3.1.2.2
  pid = struct ("Kp", -280, "Ki", -60, "Kd", -23);     # §3.1.3
  for name = robot_list ()
    name = name{1};
    [m, rel] = robot_case (root, name);
    A = m.A; B = m.B; C = m.C; D = m.D;
    n = rows (A);
    G = ss (A, B, C, D);
    Gfull = ss (A, B, eye (n), zeros (n, 1));
    ds = jobj ();

    ## --- state feedback: continuous K through a ZOH, and dlqr / mapped-pole redesigns --------
    for id = {"lqr.case1", "lqr.case3", "place.case1", "place.case4"}
      id = id{1};
      [K, pc] = controller_gains (A, B, id);
      f = @(T, dly) loop_poles (Gfull, ss ([], [], [], K, T), T, dly);
      ds = obj_set (ds, ["state_feedback." id], entry (f, Ts, scan, "K", jmat (K)));
      if (strncmp (id, "lqr", 3))
        k = str2double (id(end));
        Q = c.lqr{k}.Q; R = c.lqr{k}.R;
        g = @(T, dly) loop_poles (Gfull, ss ([], [], [], dlqr_zoh (A, B, Q, R, T), T), T, dly);
        ds = obj_set (ds, ["redesign." id], entry (g, Ts, scan, "Q", jmat (Q), "R", jmat (R), ...
                                                   "K", jmat (dlqr_zoh (A, B, Q, R, Ts))));
        ## delay-aware: dlqr on the ZOH model with one sample of input delay, always run with the
        ## delay (its "none" and "one_sample" entries are the same loop)
        h = @(T, dly) loop_poles (Gfull, delay_aware (dlqr_delayed (A, B, Q, R, T), n, T), T, 1);
        ds = obj_set (ds, ["redesign_delayed." id], entry (h, Ts, scan, "Q", jmat (Q), "R", jmat (R), ...
                                                           "K", jmat (dlqr_delayed (A, B, Q, R, Ts))));
      else
        g = @(T, dly) loop_poles (Gfull, ss ([], [], [], place_zoh (A, B, pc, T), T), T, dly);
        ds = obj_set (ds, ["redesign." id], entry (g, Ts, scan, "poles", jcplx (pc), ...
                                                   "K", jmat (place_zoh (A, B, pc, Ts))));
      endif
    endfor

    ## --- PD / PID in discrete forms around theta (thesis sign: feedback(G, C), negative gains) ---
    forms = {"pid.pd.tuned.backward_euler", pd, "backward_euler"; ...
             "pid.pid.trial.backward_euler", pid, "backward_euler"; ...
             "pid.pid.trial.tustin", pid, "tustin"};
    for k = 1:rows (forms)
      [id, gains, form] = forms{k, :};
      f = @(T, dly) loop_poles (G, pid_z (gains, T, form), T, dly);
      ds = obj_set (ds, id, entry (f, Ts, scan, "Kp", gains.Kp, "Ki", gains.Ki, "Kd", gains.Kd, ...
                                   "integral", form, "derivative", "backward_euler"));
    endfor

    ## --- compensator place.case1 with a 10x faster observer -------------------------------
    [K, pc] = controller_gains (A, B, "place.case1");
    op = 10 * pc;
    L = place (A', C', op)';
    Kc = ss (A - B*K - L*C, L, K, 0);                   # thesis eq. (4.40), from y to v = K xhat
    for meth = {"tustin", "zoh"}
      meth = meth{1};
      f = @(T, dly) loop_poles (G, c2d (Kc, T, meth), T, dly);
      ds = obj_set (ds, ["emulated.compensator.place.case1.x10." meth], ...
                    entry (f, Ts, scan, "K", jmat (K), "L", jmat (L), "method", meth));
    endfor
    for form = {"predictor", "current"}
      form = form{1};
      f = @(T, dly) loop_poles (G, compensator_zoh (A, B, C, pc, op, T, form), T, dly);
      [Kd, Ld] = gains_zoh (A, B, C, pc, op, Ts, form);
      ds = obj_set (ds, ["redesign.compensator.place.case1.x10." form], ...
                    entry (f, Ts, scan, "K", jmat (Kd), "L", jmat (Ld), "form", form));
    endfor

    ## --- sampled Kalman filters (kalmd): Qd by quadrature, Rd = Rn / Ts --------------------
    ka = jobj ();
    sd = c2d (G, Ts, "zoh");
    [Ad, Bd, Cd] = ssdata (sd);
    for k = 1:numel (c.kalman)
      Qn = c.kalman{k}.Qn; Rn = c.kalman{k}.Rn;
      Qd = gauss_legendre (@(t) expm (A*t) * Qn * expm (A'*t), 0, Ts, 8, 20);
      Qd = (Qd + Qd') / 2;
      Rd = Rn / Ts;
      [M, P, Z, e] = dlqe (Ad, eye (n), Cd, Qd, Rd);
      ka = obj_set (ka, sprintf ("lqg.case%d", k), jobj ( ...
        "Qn", jmat (Qn), "Rn", jmat (Rn), "Ts", Ts, "Qd", jmat (Qd), "Rd", jmat (Rd), ...
        "M", jmat (M), "L", jmat (Ad*M), "P", jmat (P), ...
        "estimator_poles", jcplx (sort_poles (eig (Ad - Ad*M*Cd)))));
    endfor

    p = provenance ("sampled_reference.m", {rel, "tests/oracle/lib/thesis_cases.m"});
    p = obj_set (p, "regenerate", ...
                 "cd tests/oracle && octave --no-gui --eval 'addpath(pwd); addpath(\"lib\"); sampled_reference()'");
    out = jobj ( ...
      "schema", "motobalance.oracle.sampled/1", ...
      "provenance", p, ...
      "robot_file", rel, ...
      "Ts", Ts, ...
      "scan", jobj ("ts_lo", scan.ts_lo, "ts_hi", scan.ts_hi, "grid_points", scan.grid_points, ...
                    "rel_tol", scan.rel_tol, "stability_tol", scan.stability_tol), ...
      "designs", ds, ...
      "kalmd", ka);
    write_json (fullfile (data, ["sampled_" name ".json"]), out);
    printf ("sampled_reference: wrote data/sampled_%s.json\n", name);
  endfor
endfunction

## e = entry (f, Ts, scan, key, value, ...): the poles and spectral radius at Ts and Ts_max, with
## and without the delay, for a loop-poles function f(T, delay), plus the given input keys.
function e = entry (f, Ts, scan, varargin)
  e = jobj (varargin{:});
  tags = {"none", "one_sample"};
  po = jobj (); rh = jobj (); tm = jobj (); fu = jobj ();
  for d = 0:1
    p = f (Ts, d);
    po = obj_set (po, tags{d+1}, jcplx (sort_poles (p)));
    rh = obj_set (rh, tags{d+1}, max (abs (p)));
    [t, u] = ts_max_scan (@(T) max (abs (f (T, d))), scan);
    tm = obj_set (tm, tags{d+1}, t);
    fu = obj_set (fu, tags{d+1}, u);
  endfor
  e = obj_set (e, "loop_poles", po);
  e = obj_set (e, "spectral_radius", rh);
  e = obj_set (e, "ts_max", tm);
  e = obj_set (e, "first_unstable", fu);
endfunction

## p = loop_poles (Gc, Cd, T, delay): poles of the sampled-data loop of the continuous plant Gc
## (c2d "zoh" at T) and the discrete controller Cd (from y to v), optionally with z^-1 after the
## controller, u = r - v. The loop is closed as a linear fractional transformation of the
## block-diagonal open system (not with Octave's feedback(), which goes through a descriptor
## form that drops or adds states when the controller has a large feedthrough):
## w = [u; y_in] = F [y; v] + H r with F = [0, -I; I, 0], so
## A_cl = blkdiag(Ad, Ac) + blkdiag(Bd, Bc) (I - F blkdiag(Dd, Dc))^-1 F blkdiag(Cd, Cc).
function p = loop_poles (Gc, Cd, T, delay)
  [Ad, Bd, Cp, Dp] = ssdata (c2d (Gc, T, "zoh"));
  [Ac, Bc, Cc, Dc] = ssdata (Cd);
  m = columns (Bd); q = rows (Cp);
  if (delay)      # z^-1 after the controller: states [xc; w], w+ = Cc xc + Dc y, v = w
    nc = rows (Ac);
    Ac = [Ac, zeros(nc, m); Cc, zeros(m)];
    Bc = [Bc; Dc];
    Cc = [zeros(m, nc), eye(m)];
    Dc = zeros (m, q);
  endif
  F = [zeros(m, q), -eye(m); eye(q), zeros(q, m)];
  Db = blkdiag (Dp, Dc);
  Acl = blkdiag (Ad, Ac) + blkdiag (Bd, Bc) * ((eye (m + q) - F * Db) \ (F * blkdiag (Cp, Cc)));
  p = eig (Acl);
endfunction

## [t, u] = ts_max_scan (rho, scan): the last stable and the first unstable sampling period:
## a log grid from ts_lo to ts_hi, then bisection (geometric midpoints) on the first loss.
## t = [] (null) when unstable at ts_lo, u = [] when stable on the whole grid (t = ts_hi).
function [t, u] = ts_max_scan (rho, scan)
  g = scan.ts_lo * (scan.ts_hi / scan.ts_lo) .^ ((0:scan.grid_points-1) / (scan.grid_points - 1));
  g(end) = scan.ts_hi;
  lim = 1 - scan.stability_tol;
  t = []; u = [];
  lo = 0;
  for k = 1:numel (g)
    if (rho (g(k)) < lim)
      lo = g(k);
      continue;
    endif
    if (k == 1)
      return;
    endif
    hi = g(k);
    while (hi - lo > scan.rel_tol * lo)
      mid = sqrt (lo * hi);
      if (rho (mid) < lim)
        lo = mid;
      else
        hi = mid;
      endif
    endwhile
    t = lo; u = hi;
    return;
  endfor
  t = scan.ts_hi;
endfunction

## K = dlqr_zoh (A, B, Q, R, T): dlqr with the same weights on the ZOH model at T.
function K = dlqr_zoh (A, B, Q, R, T)
  [Ad, Bd] = zoh_ab (A, B, T);
  K = dlqr (Ad, Bd, Q, R);
endfunction

## K = dlqr_delayed (A, B, Q, R, T): dlqr on xi = [x; u_a], xi+ = [Ad, Bd; 0, 0] xi + [0; I] u,
## with the weight blkdiag(Q, 0): the gain [Kx, Ku] of u = -Kx x - Ku u_a.
function K = dlqr_delayed (A, B, Q, R, T)
  [Ad, Bd] = zoh_ab (A, B, T);
  n = rows (A); m = columns (B);
  K = dlqr ([Ad, Bd; zeros(m, n + m)], [zeros(n, m); eye(m)], blkdiag (Q, zeros (m)), R);
endfunction

## Cd = delay_aware (K, n, T): the controller from x to v (u_applied = -v one sample later) that
## feeds back its own previous output c = v[k-1] = -u_a: v = Kx x - Ku c, c+ = v.
function Cd = delay_aware (K, n, T)
  Kx = K(:, 1:n); Ku = K(:, n+1:end);
  Cd = ss (-Ku, Kx, -Ku, Kx, T);
endfunction

## K = place_zoh (A, B, p, T): placement of exp(p T) on the ZOH model at T.
function K = place_zoh (A, B, p, T)
  [Ad, Bd] = zoh_ab (A, B, T);
  K = place (Ad, Bd, exp (p(:) * T));
endfunction

## [Ad, Bd] = zoh_ab (A, B, T): zero-order-hold matrices from one exponential.
function [Ad, Bd] = zoh_ab (A, B, T)
  n = rows (A); mm = columns (B);
  E = expm ([A, B; zeros(mm, n + mm)] * T);
  Ad = E(1:n, 1:n); Bd = E(1:n, n+1:end);
endfunction

## [K, L] = gains_zoh (A, B, C, pc, po, T, form): K = place of exp(pc T); L the predictor gain
## (eig(Ad - L C) = exp(po T)) or the current-estimate gain M (eig(Ad - M C Ad) = exp(po T)).
function [K, L] = gains_zoh (A, B, C, pc, po, T, form)
  [Ad, Bd] = zoh_ab (A, B, T);
  K = place (Ad, Bd, exp (pc(:) * T));
  if (strcmp (form, "predictor"))
    L = place (Ad', C', exp (po(:) * T))';
  else
    L = place (Ad', (C*Ad)', exp (po(:) * T))';
  endif
endfunction

## Cd = compensator_zoh (A, B, C, pc, po, T, form): the discrete observer-based compensator from
## y to v = K xhat on the ZOH model (D = 0). Predictor: xhat+ = Ad xhat + Bd u + L (y - C xhat),
## u = -K xhat. Current (Franklin-Powell): xbar+ = Ad xhat + Bd u, xhat = xbar + M (y - C xbar),
## u = -K xhat, i.e. xbar+ = (Ad - Bd K)(I - M C) xbar + (Ad - Bd K) M y, v = K (I - M C) xbar + K M y.
function Cd = compensator_zoh (A, B, C, pc, po, T, form)
  [Ad, Bd] = zoh_ab (A, B, T);
  [K, L] = gains_zoh (A, B, C, pc, po, T, form);
  n = rows (A);
  if (strcmp (form, "predictor"))
    Cd = ss (Ad - Bd*K - L*C, L, K, 0, T);
  else
    F = Ad - Bd*K; W = eye (n) - L*C;
    Cd = ss (F*W, F*L, K*W, K*L, T);
  endif
endfunction

## Cd = pid_z (g, T, integral_form): the discrete PID Kp + Ki F(z) + Kd (z - 1) / (T z) as an ss
## object in parallel form, states [integral; derivative] (terms with a zero gain left out):
##   integral, backward Euler  Ki T z / (z - 1)         = Ki T (1 + 1 / (z - 1)):  x+ = x + e, Ki T (x + e)
##   integral, Tustin          Ki (T/2) (z + 1) / (z - 1) = Ki T / 2 + Ki T / (z - 1)
##   derivative, backward Euler Kd (z - 1) / (T z)       = (Kd / T) (1 - 1 / z):   x+ = e, (Kd / T) (e - x)
## The parallel form keeps Kp and Ki in entries of their own; the companion form of the combined
## polynomial (or Octave's ss(tf), which also drops the integrator at tiny T) buries them in the
## low digits of Kd / T.
function Cd = pid_z (g, T, integral_form)
  a = []; b = zeros (0, 1); c = zeros (1, 0); d = g.Kp;
  if (g.Ki != 0)
    a(end+1, end+1) = 1; b(end+1, 1) = 1; c(1, end+1) = g.Ki * T;
    if (strcmp (integral_form, "tustin"))
      d += g.Ki * T / 2;
    else
      d += g.Ki * T;
    endif
  endif
  if (g.Kd != 0)
    a(end+1, end+1) = 0; b(end+1, 1) = 1; c(1, end+1) = -g.Kd / T;
    d += g.Kd / T;
  endif
  if (isempty (a))
    Cd = ss ([], [], [], d, T);
  else
    Cd = ss (a, b, c, d, T);
  endif
endfunction

## S = gauss_legendre (f, a, b, pieces, order): composite Gauss-Legendre quadrature of the
## matrix-valued f over [a, b] (nodes and weights by Golub-Welsch); for the smooth integrands
## here (|A| Ts ~ 0.1) 8 pieces of order 20 are exact to rounding.
function S = gauss_legendre (f, a, b, pieces, order)
  k = 1:order-1;
  J = diag (k ./ sqrt (4*k.^2 - 1), 1); J = J + J';
  [V, E] = eig (J);
  x = diag (E); w = 2 * V(1, :)'.^2;
  h = (b - a) / pieces;
  S = 0;
  for i = 0:pieces-1
    c = a + (i + 0.5) * h;
    for j = 1:order
      S = S + (h / 2) * w(j) * f (c + (h / 2) * x(j));
    endfor
  endfor
endfunction
