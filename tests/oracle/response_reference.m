## -*- texinfo -*-
## response_reference ()
## Reference responses on the thesis's grids, for every robot file:
##  - samples of the impulse response (at the input u) of theta and theta_dot for the
##    closed loops (A - BK, B, C, D) of lqr.case1 and place.case4, t = 0:0.01:5,
##    from Octave's impulse() (checked against C expm(A t) B sample by sample);
##  - the metrics of docs/contract.md (response_metrics.m) for those, for every place and lqr
##    case, for the 15 compensators of §4.7 and for the two LQG initial responses of §5.3.
## Writes data/response_<robot>.json; see README.md for the keys.
function response_reference ()
  [here, root, data] = oracle_dirs ();
  pkg load control
  warning ("off", "backtrace");
  c = thesis_cases ();
  t = (0:500)' * 0.01;            # 0:0.01:5
  t4 = (0:400)' * 0.01;           # 0:0.01:4 (LQG)
  for name = robot_list ()
    name = name{1};
    [m, rel] = robot_case (root, name);
    A = m.A; B = m.B; C = m.C; D = m.D;
    n = rows (A);
    Cy = [1, 0, 0; 0, 1, 0];       # theta, theta_dot

    ## --- sampled impulse responses ----------------------------------------------------
    imp = jobj ();
    for id = {"lqr.case1", "place.case4"}
      id = id{1};
      K = controller_gains (A, B, id);
      Acl = A - B*K;
      [y, ye, dif] = impulse_samples (Acl, B, Cy, t);
      imp = obj_set (imp, id, jobj ( ...
        "K", jmat (K), ...
        "closed_loop", jobj ("A", jmat (Acl), "B", jmat (B), "C", jmat (C), "D", jmat (D)), ...
        "samples", jobj ("impulse.theta", jvec (y(:, 1)), "impulse.theta_dot", jvec (y(:, 2))), ...
        "metrics", jobj ("impulse.theta", response_metrics (t, y(:, 1)), ...
                         "impulse.theta_dot", response_metrics (t, y(:, 2))), ...
        "expm_max_abs_diff", jobj ("impulse.theta", dif(1), "impulse.theta_dot", dif(2))));
    endfor

    ## --- metrics only: state feedback ---------------------------------------------------
    met = jobj ();
    ids = [arrayfun(@(k) sprintf ("place.case%d", k), 1:5, "uniformoutput", false), ...
           arrayfun(@(k) sprintf ("lqr.case%d", k), 1:3, "uniformoutput", false)];
    for i = 1:numel (ids)
      K = controller_gains (A, B, ids{i});
      [y, ye, dif] = impulse_samples (A - B*K, B, Cy, t);
      met = obj_set (met, ids{i}, jobj ( ...
        "impulse.theta", response_metrics (t, y(:, 1)), ...
        "impulse.theta_dot", response_metrics (t, y(:, 2)), ...
        "expm_max_abs_diff", max (dif)));
    endfor
    ## --- metrics only: compensators (thesis appendix .5, G = feedback(plant, compensator))
    ## The impulse w enters at the plant input: u = w - K xhat, xhat' = (A-BK-LC) xhat + L y.
    ## In the coordinates (x, e = x - xhat):  x' = (A-BK) x + BK e + B w,  e' = (A-LC) e + B w.
    ## Samples are C expm(Ae t) Be in these coordinates: in (x, xhat) coordinates, with the
    ## 1e9-sized L C block, both expm and Octave's impulse lose up to 1e-8 (see README).
    for i = 1:numel (c.obs_controllers)
      cid = c.obs_controllers{i};
      [K, pc] = controller_gains (A, B, cid);
      for N = c.obs_N
        L = place_checked (A', C', N * pc)';
        Ae = [A - B*K, B*K; zeros(n), A - L*C];
        Be = [B; B];
        Ce = [Cy, zeros(2, n)];
        ye = zeros (numel (t), 2);
        for k = 1:numel (t)
          ye(k, :) = (Ce * expm (Ae * t(k)) * Be)';
        endfor
        Aa = [A, -B*K; L*C, A - B*K - L*C];
        yo = impulse (ss (Aa, [B; zeros(n, 1)], [C, zeros(1, n)], 0), t);
        met = obj_set (met, sprintf ("compensator.%s.x%d", cid, N), jobj ( ...
          "impulse.theta", response_metrics (t, ye(:, 1)), ...
          "impulse.theta_dot", response_metrics (t, ye(:, 2)), ...
          "octave_impulse_xxhat_max_abs_diff", max (abs (yo - ye(:, 1)))));
      endfor
    endfor

    ## --- LQG initial responses (appendix .6, §5.3) ------------------------------------
    K3 = controller_gains (A, B, c.lqg_controller);
    lqg = jobj ();
    names = {"initial.theta", "initial.theta_dot", "initial.omega", ...
             "initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
    for k = 1:numel (c.kalman)
      [~, P] = lqr (A', C', c.kalman{k}.Qn, c.kalman{k}.Rn);
      [~, Lt] = riccati_newton (A', C', c.kalman{k}.Qn, c.kalman{k}.Rn, [], P);
      L = Lt';
      Acl = [A - B*K3, B*K3; zeros(n), A - L*C];
      z = initial (ss (Acl, zeros (2*n, 1), eye (2*n), zeros (2*n, 1)), c.lqg_x0, t4);
      ze = zeros (numel (t4), 2*n);
      for j = 1:numel (t4)
        ze(j, :) = (expm (Acl * t4(j)) * c.lqg_x0)';
      endfor
      mm = jobj ();
      for j = 1:numel (names)
        mm = obj_set (mm, names{j}, response_metrics (t4, z(:, j)));
      endfor
      lqg = obj_set (lqg, sprintf ("lqg.case%d", k), jobj ( ...
        "K", jmat (K3), "L", jmat (L), "x0", jvec (c.lqg_x0), ...
        "grid", jobj ("start", 0, "step", 0.01, "count", numel (t4)), ...
        "metrics", mm, ...
        "expm_max_abs_diff", max (abs (z(:) - ze(:)))));
    endfor

    out = jobj ( ...
      "schema", "motobalance.oracle.response/1", ...
      "provenance", provenance ("response_reference.m", {rel, "tests/oracle/lib/thesis_cases.m"}), ...
      "robot_file", rel, ...
      "grid", jobj ("start", 0, "step", 0.01, "count", numel (t)), ...
      "t", jvec (t), ...
      "impulse", imp, ...
      "metrics", met, ...
      "lqg", lqg);
    write_json (fullfile (data, ["response_" name ".json"]), out);
    printf ("response_reference: wrote data/response_%s.json\n", name);
  endfor
endfunction
