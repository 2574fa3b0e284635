## -*- texinfo -*-
## m = robot_model (r)
## The linear model of a robot read by read_robot.
## For a [robot] table the thesis's formulas (section 2.4, eq. (2.14); section 2.6, eq. (2.19)):
##   A1 = m_r l_AB^2 + m_w l_AC^2 + I_r_B + I_w_C,   B1 = m_r l_AB + m_w l_AC,   J = A1 - I_w_C
##   A = [0 1 0; g B1/J 0 K_t K_e/(R_m J); -g B1/J 0 -A1 K_t K_e/(R_m I_w_C J)]
##   B = [0; -K_t/(R_m J); A1 K_t/(R_m I_w_C J)],  C = [1 0 0],  D = 0,  F = [0; 1/J; -1/J]
## For a [model] table the matrices as given (F empty when absent).
## Fields: A, B, C, D, F, source ("parameters" or "matrices"), A1, B1, J (parameters only).
function m = robot_model (r)
  if (isfield (r, "robot"))
    p = r.robot;
    A1 = p.m_r * p.l_AB^2 + p.m_w * p.l_AC^2 + p.I_r_B + p.I_w_C;
    B1 = p.m_r * p.l_AB + p.m_w * p.l_AC;
    J = A1 - p.I_w_C;
    m.A = [0, 1, 0;
           p.g * B1 / J, 0, p.K_t * p.K_e / (p.R_m * J);
           -p.g * B1 / J, 0, -A1 * p.K_t * p.K_e / (p.R_m * p.I_w_C * J)];
    m.B = [0; -p.K_t / (p.R_m * J); A1 * p.K_t / (p.R_m * p.I_w_C * J)];
    m.C = [1, 0, 0];
    m.D = 0;
    m.F = [0; 1 / J; -1 / J];
    m.source = "parameters";
    m.A1 = A1; m.B1 = B1; m.J = J;
  else
    p = r.model;
    m.A = p.A; m.B = p.B; m.C = p.C; m.D = p.D;
    if (isfield (p, "F"))
      m.F = p.F;
    else
      m.F = [];
    endif
    m.source = "matrices";
  endif
endfunction
