#!/usr/bin/env python3
"""List functions over 80 lines in src/ (brace matching from the `fn` line). Run from the crate root."""
import os, re
out = []
for root, _, files in os.walk('src'):
    for f in files:
        if not f.endswith('.rs'): continue
        p = os.path.join(root, f); ls = open(p).read().split('\n')
        i = 0
        while i < len(ls):
            m = re.match(r'^(\s*)(pub(\([a-z]+\))? )?(const )?(unsafe )?fn (\w+)', ls[i])
            if m:
                depth = 0; started = False; j = i
                while j < len(ls):
                    code = re.sub(r'//.*', '', ls[j]); code = re.sub(r'"(\\.|[^"\\])*"', '""', code); code = re.sub(r"'(\\.|[^'\\])'", "''", code)
                    depth += code.count('{') - code.count('}')
                    if '{' in code: started = True
                    if started and depth <= 0: break
                    if not started and code.rstrip().endswith(';'): break
                    j += 1
                n = j - i + 1
                if started and n > 80: out.append((n, p, i + 1, m.group(6)))
                i += 1
            else: i += 1
for n, p, l, name in sorted(out, reverse=True): print(n, f'{p}:{l}', name)
print(len(out), 'functions over 80 lines')
