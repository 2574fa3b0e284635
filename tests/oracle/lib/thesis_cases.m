## c = thesis_cases (): the design inputs of the thesis, chapters 4 and 5.
##   c.place{k}  Table 4.1 pole sets (listed p_2, p_1, p_3 as printed)
##   c.lqr{k}    §4.5: case 1 Q = I, r = 0.01 (4.21, 4.23); case 2 Bryson (4.24)-(4.28),
##               Q = diag(100, 0.25, 1e-5), r = 0.0069 as printed (1/12^2 = 0.006944...);
##               case 3 the same Q, r = 0.000069 (4.30)
##   c.obs       §4.7: observers N = 5, 8, 10 times the controller's closed-loop poles for
##               place cases 4, 1, 3 and lqr cases 1, 3 (Tables 4.6-4.15)
##   c.kalman{k} §5.3: case 1 Qn = diag(1e-5, 1e-4, 1e-4), Rn = 1e-7 (5.17);
##               case 2 Qn = 0.01 I, Rn = 1e-9 (5.20, appendix .6); both with K of lqr case 3
##   c.Ts        sampling time of the discrete-time data (appendix .4)
function c = thesis_cases ()
  c.place = {[-9.835, -9.816, -0.6475], ...
             [-9.835, -9.816, -20], ...
             [-9.835, -9.816, -100], ...
             [-60, -30, -20], ...
             [-60, -40, -0.6475]};
  Qb = diag ([100, 0.25, 1e-5]);
  c.lqr = {struct("Q", eye (3), "R", 0.01, "thesis", "eq. (4.21)-(4.23)"), ...
           struct("Q", Qb, "R", 0.0069, "thesis", "eq. (4.24)-(4.29)"), ...
           struct("Q", Qb, "R", 0.000069, "thesis", "eq. (4.30)")};
  c.obs_controllers = {"place.case4", "place.case1", "place.case3", "lqr.case1", "lqr.case3"};
  c.obs_tables = {"Table 4.6, 4.7", "Table 4.8, 4.9", "Table 4.10, 4.11", "Table 4.12, 4.13", "Table 4.14, 4.15"};
  c.obs_N = [5, 8, 10];
  c.kalman = {struct("Qn", diag ([1e-5, 1e-4, 1e-4]), "Rn", 1e-7, "thesis", "eq. (5.17), (5.18); Table 5.2"), ...
              struct("Qn", 0.01 * eye (3), "Rn", 1e-9, "thesis", "eq. (5.20), (5.21); Table 5.3; appendix .6")};
  c.lqg_controller = "lqr.case3";
  c.lqg_x0 = [0.05; 0.1; 0; 0.1; 0.1; 0.1];       # (5.19): x(0) then e(0)
  c.Ts = 0.01;
endfunction
