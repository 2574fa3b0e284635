## -*- texinfo -*-
## s = json_value (v, indent)
## Encode an Octave value as JSON text, with every double printed as %.17g
## (17 significant digits: enough to reproduce the IEEE double exactly).
##
## Values are mapped as follows (see jmat, jvec, jcplx, jobj for the tags):
##   {"#mat", M}   real matrix            -> array of rows  [[..], [..]]
##   {"#vec", v}   real vector            -> flat array      [..]
##   {"#cplx", v}  complex vector         -> array of pairs  [[re, im], ..]
##   {"#obj", {k1, v1, k2, v2, ...}}       -> object with keys in this order
##   struct (scalar)                      -> object, fields in definition order
##   other cell                           -> array of the encoded elements
##   char                                 -> string
##   logical scalar                       -> true / false
##   real scalar                          -> number ([] -> null, NaN/Inf -> null)
## An untagged non-scalar numeric value is an error: the shape must be explicit.
function s = json_value (v, indent = 0)
  pad  = repmat (" ", 1, indent);
  pad2 = repmat (" ", 1, indent + 2);
  if (iscell (v) && numel (v) == 2 && ischar (v{1}) && ! isempty (v{1}) && v{1}(1) == "#")
    tag = v{1}; x = v{2};
    switch (tag)
      case "#mat"
        if (! isreal (x))
          error ("json_value: #mat needs a real matrix");
        endif
        if (isempty (x))
          s = "[]"; return;
        endif
        rows_s = cell (rows (x), 1);
        for i = 1:rows (x)
          rows_s{i} = ["[" num_list(x(i, :)) "]"];
        endfor
        if (rows (x) == 1)
          s = ["[" rows_s{1} "]"];
        else
          s = ["[\n" pad2 strjoin(rows_s', [",\n" pad2]) "\n" pad "]"];
        endif
      case "#vec"
        if (! isreal (x))
          error ("json_value: #vec needs a real vector");
        endif
        s = ["[" num_list(x(:).') "]"];
      case "#cplx"
        x = x(:);
        parts = cell (numel (x), 1);
        for i = 1:numel (x)
          parts{i} = ["[" num_str(real (x(i))) ", " num_str(imag (x(i))) "]"];
        endfor
        s = ["[" strjoin(parts', ", ") "]"];
      case "#obj"
        kv = x;
        n = numel (kv) / 2;
        if (n == 0)
          s = "{}"; return;
        endif
        parts = cell (n, 1);
        for i = 1:n
          parts{i} = [pad2 str_json(kv{2*i-1}) ": " json_value(kv{2*i}, indent + 2)];
        endfor
        s = ["{\n" strjoin(parts', ",\n") "\n" pad "}"];
      otherwise
        error ("json_value: unknown tag %s", tag);
    endswitch
  elseif (isstruct (v))
    if (numel (v) != 1)
      error ("json_value: struct arrays are not supported, use a cell");
    endif
    f = fieldnames (v);
    kv = cell (1, 2 * numel (f));
    for i = 1:numel (f)
      kv{2*i-1} = f{i};
      kv{2*i} = v.(f{i});
    endfor
    s = json_value ({"#obj", kv}, indent);
  elseif (iscell (v))
    if (isempty (v))
      s = "[]"; return;
    endif
    parts = cell (numel (v), 1);
    for i = 1:numel (v)
      parts{i} = [pad2 json_value(v{i}, indent + 2)];
    endfor
    s = ["[\n" strjoin(parts', ",\n") "\n" pad "]"];
  elseif (ischar (v))
    s = str_json (v);
  elseif (islogical (v) && isscalar (v))
    if (v)
      s = "true";
    else
      s = "false";
    endif
  elseif (isnumeric (v) && isempty (v))
    s = "null";
  elseif (isnumeric (v) && isscalar (v))
    if (! isreal (v))
      error ("json_value: complex scalar must be tagged #cplx");
    endif
    s = num_str (double (v));
  else
    error ("json_value: value of class %s and size %s needs a tag", class (v), mat2str (size (v)));
  endif
endfunction

function s = num_list (x)
  parts = arrayfun (@num_str, double (x), "uniformoutput", false);
  s = strjoin (parts, ", ");
endfunction

function s = num_str (x)
  if (! isfinite (x))
    s = "null";
  else
    s = sprintf ("%.17g", x);
  endif
endfunction

function s = str_json (t)
  t = strrep (t, "\\", "\\\\");
  t = strrep (t, "\"", "\\\"");
  t = strrep (t, "\n", "\\n");
  t = strrep (t, "\t", "\\t");
  s = ["\"" t "\""];
endfunction
