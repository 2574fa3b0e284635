## [m, rel] = robot_case (root, name): the model of the robot file robots/<name>.toml (robot_model
## of read_robot) and that file's path relative to the repository root `root`.
function [m, rel] = robot_case (root, name)
  rel = ["robots/" name ".toml"];
  m = robot_model (read_robot (fullfile (root, rel)));
endfunction
