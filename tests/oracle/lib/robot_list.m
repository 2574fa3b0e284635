## names = robot_list (): the robot files (without .toml) that the oracle covers.
function names = robot_list ()
  names = {"arduino-kit-rev2", "appendix-geometry", "heavy-wheel", "thesis-printed"};
endfunction
