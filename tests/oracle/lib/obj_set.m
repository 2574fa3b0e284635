## t = obj_set (t, key, value): append (or replace) a key of a jobj object.
function t = obj_set (t, key, value)
  kv = t{2};
  for i = 1:2:numel (kv)
    if (strcmp (kv{i}, key))
      kv{i+1} = value;
      t{2} = kv;
      return;
    endif
  endfor
  kv(end+1:end+2) = {key, value};
  t{2} = kv;
endfunction
