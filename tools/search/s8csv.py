#!/usr/bin/env python3
import csv, sys
for f in sys.argv[1:]:
    rows = list(csv.DictReader(open(f)))
    print(f, " ".join(f"{float(r['theta_deg']):.2f}:{'W'+r['longest_walk_cycles'] if int(r['longest_walk_cycles'] or 0)>5 else ''}{'T'+r['longest_trot_cycles'] if int(r['longest_trot_cycles'] or 0)>5 else ''}{'F' if r['fell']!='0' else ''}({float(r['frac_walk']):.2f}/{float(r['frac_trot']):.2f})" for r in rows))
