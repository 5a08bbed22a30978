#!/usr/bin/env python3
"""Write a robot TOML: assets/robot-trot.toml (the first model) with the keys of SET.json replaced (each marked with a
comment giving the first model's value). usage: draw_to_toml.py SET.json OUT.toml HEADER.txt"""
import json, re, sys
s = json.load(open(sys.argv[1])); out = sys.argv[2]; header = open(sys.argv[3]).read()
lines = open("assets/robot-trot.toml").read().split("\n")
section = None; done = set()
for i, l in enumerate(lines):
    m = re.match(r"^\[(\w+)\]", l)
    if m: section = m.group(1); continue
    m = re.match(r"^(\w+)\s*=\s*(.*?)(\s*#.*)?$", l)
    if not m or section is None: continue
    key, val = m.group(1), m.group(2)
    for k, v in s.items():
        parts = k.split(".")
        if parts[0] != section or parts[1] != key: continue
        newv = f'"{v}"' if isinstance(v, str) else repr(v)
        if len(parts) == 3:   # array element
            arr = [x.strip() for x in val.strip("[]").split(",")]
            old = arr[int(parts[2])]
            if float(old) == float(v): done.add(k); continue
            arr[int(parts[2])] = repr(v)
            val = "[" + ", ".join(arr) + "]"
            lines[i] = f"{key} = {val}   # sigma8 variant: element {parts[2]} was {old}"
        else:
            if val.strip('"') == str(v) or (not isinstance(v, str) and float(val) == float(v)):
                done.add(k); continue
            lines[i] = f"{key} = {newv}   # sigma8 variant (shipped: {val})"
        done.add(k)
missing = set(s) - done
assert not missing, missing
open(out, "w").write(header + "\n".join(lines))
