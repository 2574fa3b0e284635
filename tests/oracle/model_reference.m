## -*- texinfo -*-
## model_reference ()
## Reference data for the plant model of every robot file (thesis chapter 2, §4.2):
## matrices, poles, transmission zeros, transfer function, zpk, ctrb/obsv and dcgain.
## Writes data/model_<robot>.json; see README.md for the keys.
function model_reference ()
  [here, root, data] = oracle_dirs ();
  pkg load control
  for name = robot_list ()
    name = name{1};
    rel = ["robots/" name ".toml"];
    r = read_robot (fullfile (root, rel));
    m = robot_model (r);
    A = m.A; B = m.B; C = m.C; D = m.D;
    sys = ss (A, B, C, D);

    if (isfield (r, "robot"))
      robot = r.robot;
      inter = jobj ("A1", m.A1, "B1", m.B1, "J", m.J);
    else
      robot = jobj ("name", r.model.name, "V_max", r.model.V_max);
      inter = [];
    endif

    ## transfer function by Octave (SLICOT TB04BD), denominator made monic
    [num, den] = tfdata (tf (sys), "vector");
    num = num / den(1); den = den / den(1);
    ## independent cross-check from the structure of the motorcycle's matrices
    ## (A(1,:) = [0 1 0], A(:,2) = [1;0;0], B(1) = 0, C = [1 0 0], D = 0), by cofactors:
    ##   den(s) = s^3 - a33 s^2 - a21 s + (a21 a33 - a23 a31),  num(s) = b2 s + (a23 b3 - a33 b2)
    num_f = [B(2), A(2,3)*B(3) - A(3,3)*B(2)];
    den_f = [1, -A(3,3), -A(2,1), A(2,1)*A(3,3) - A(2,3)*A(3,1)];
    [zz, zp, zk] = zpkdata (sys, "vector");

    Co = ctrb (A, B); Ob = obsv (A, C);
    out = jobj ( ...
      "schema", "motobalance.oracle.model/1", ...
      "provenance", provenance ("model_reference.m", {rel}), ...
      "robot_file", rel, ...
      "source", m.source, ...
      "robot", robot, ...
      "intermediates", inter, ...
      "A", jmat (A), "B", jmat (B), "C", jmat (C), "D", jmat (D), "F", jmat (m.F), ...
      "poles", jcplx (sort_poles (pole (sys))), ...
      "zeros", jcplx (sort_poles (zero (sys))), ...
      "tf", jobj ("num", jvec (num), "den", jvec (den)), ...
      "tf_formula", jobj ("num", jvec (num_f), "den", jvec (den_f)), ...
      "zpk", jobj ("zeros", jcplx (sort_poles (zz)), "poles", jcplx (sort_poles (zp)), "gain", zk), ...
      "ctrb", jmat (Co), "ctrb_rank", rank (Co), "ctrb_cond", cond (Co), ...
      "obsv", jmat (Ob), "obsv_rank", rank (Ob), "obsv_cond", cond (Ob), ...
      "dcgain", dcgain (sys));
    write_json (fullfile (data, ["model_" name ".json"]), out);
    printf ("model_reference: wrote data/model_%s.json\n", name);
  endfor
endfunction
