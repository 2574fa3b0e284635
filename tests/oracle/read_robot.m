## -*- texinfo -*-
## r = read_robot (path)
## Read a motobalance robot file (the small TOML subset of docs/robot-files.md) with plain regexp.
##
## Understood: comments (# to end of line, outside strings), [table] headers,
## key = value with value a "string", true/false, a number, or an array of numbers
## or of rows ([[a, b], [c, d]]), which may span several lines.
## Returns a struct with one field per table, e.g. r.robot.m_r or r.model.A
## (an array of rows becomes a matrix, a flat array a row vector).
##
## A [robot] table must hold exactly the parameters of Table 2.1 (plus name and V_max),
## each finite and positive; a [model] table A, B, C, D, optional F, name, V_max.
function r = read_robot (path)
  txt = fileread (path);
  lines = regexp (txt, '\r?\n', "split");
  r = struct ();
  section = "";
  key = ""; buf = "";
  for i = 1:numel (lines)
    line = strtrim (strip_comment (lines{i}));
    if (isempty (line))
      continue;
    endif
    if (isempty (key))
      tok = regexp (line, '^\[\s*([A-Za-z0-9_-]+)\s*\]$', "tokens", "once");
      if (! isempty (tok))
        section = tok{1};
        if (isfield (r, section))
          error ("read_robot: %s: table [%s] given twice", path, section);
        endif
        r.(section) = struct ();
        continue;
      endif
      tok = regexp (line, '^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$', "tokens", "once");
      if (isempty (tok))
        error ("read_robot: %s:%d: cannot parse '%s'", path, i, line);
      endif
      if (isempty (section))
        error ("read_robot: %s:%d: key outside a table", path, i);
      endif
      key = tok{1}; buf = tok{2};
    else
      buf = [buf " " line];
    endif
    if (bracket_depth (buf) == 0)
      if (isfield (r.(section), key))
        error ("read_robot: %s: key %s given twice", path, key);
      endif
      r.(section).(key) = parse_value (buf, path, key);
      key = ""; buf = "";
    endif
  endfor
  if (! isempty (key))
    error ("read_robot: %s: unterminated array for key %s", path, key);
  endif
  check (r, path);
endfunction

function s = strip_comment (line)
  ## keep everything up to the first # that is not inside a "string"
  tok = regexp (line, '^((?:[^"#]|"[^"]*")*)', "tokens", "once");
  if (isempty (tok))
    s = "";
  else
    s = tok{1};
  endif
endfunction

function d = bracket_depth (s)
  s = regexprep (s, '"[^"]*"', "");
  d = sum (s == "[") - sum (s == "]");
endfunction

function v = parse_value (s, path, key)
  s = strtrim (s);
  if (! isempty (regexp (s, '^".*"$', "once")))
    v = s(2:end-1);
  elseif (strcmp (s, "true") || strcmp (s, "false"))
    v = strcmp (s, "true");
  elseif (! isempty (regexp (s, '^\[\s*\[', "once")))
    rows_t = regexp (s, '\[([^\[\]]*)\]', "tokens");
    M = [];
    for i = 1:numel (rows_t)
      row = numbers (rows_t{i}{1}, path, key);
      if (i > 1 && numel (row) != columns (M))
        error ("read_robot: %s: rows of %s differ in length", path, key);
      endif
      M(i, :) = row;
    endfor
    v = M;
  elseif (! isempty (regexp (s, '^\[.*\]$', "once")))
    v = numbers (s(2:end-1), path, key);
  else
    v = number (s, path, key);
  endif
endfunction

function x = numbers (s, path, key)
  parts = strtrim (strsplit (s, ","));
  parts = parts(! cellfun (@isempty, parts));     # TOML allows a trailing comma
  x = cellfun (@(p) number (p, path, key), parts);
endfunction

function x = number (s, path, key)
  s = strrep (strtrim (s), "_", "");                 # TOML digit separators
  if (isempty (regexp (s, '^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$', "once")))
    error ("read_robot: %s: %s: '%s' is not a number", path, key, s);
  endif
  x = str2double (s);
endfunction

function check (r, path)
  tables = fieldnames (r);
  params = {"m_r", "m_w", "l_AB", "l_AC", "I_r_B", "I_w_C", "K_e", "K_t", "R_m", "g", "V_max"};
  for t = 1:numel (tables)
    switch (tables{t})
      case "robot"
        s = r.robot;
        extra = setdiff (fieldnames (s), [params, {"name"}]);
        missing = setdiff (params, fieldnames (s));
        if (! isempty (extra))
          error ("read_robot: %s: unknown key(s) %s", path, strjoin (extra', ", "));
        endif
        if (! isempty (missing))
          error ("read_robot: %s: missing key(s) %s", path, strjoin (missing, ", "));
        endif
        for i = 1:numel (params)
          x = s.(params{i});
          if (! (isnumeric (x) && isscalar (x) && isfinite (x) && x > 0))
            error ("read_robot: %s: %s must be finite and positive", path, params{i});
          endif
        endfor
      case "model"
        s = r.model;
        extra = setdiff (fieldnames (s), {"name", "A", "B", "C", "D", "F", "V_max"});
        if (! isempty (extra))
          error ("read_robot: %s: unknown key(s) %s", path, strjoin (extra', ", "));
        endif
        for k = {"A", "B", "C", "D"}
          if (! isfield (s, k{1}))
            error ("read_robot: %s: [model] needs %s", path, k{1});
          endif
        endfor
      otherwise
        error ("read_robot: %s: unknown table [%s]", path, tables{t});
    endswitch
  endfor
  if (! (isfield (r, "robot") || isfield (r, "model")))
    error ("read_robot: %s: needs a [robot] or a [model] table", path);
  endif
endfunction
