"""Replace README.md blocks from the output of studies/tables.py.

    python studies/tables.py > out/tables.md && python studies/splice.py out/tables.md

README.md marks each generated block with <!-- gen:NAME --> ... <!-- /gen:NAME -->; NAME is a
section of tables.py's output (<!-- NAME --> headers). Blocks without a marker are left alone.
"""
import re
import sys

src = open(sys.argv[1]).read()
parts = {}
for m in re.finditer(r"<!-- (\w+) -->\n(.*?)(?=\n<!-- \w+ -->|\Z)", src, re.S):
    parts[m.group(1)] = m.group(2).strip("\n")
readme = open("README.md").read()
for name, body in parts.items():
    pat = re.compile(rf"(<!-- gen:{name} -->\n)(.*?)(\n<!-- /gen:{name} -->)", re.S)
    if pat.search(readme):
        readme = pat.sub(lambda m: m.group(1) + body + m.group(3), readme)
        print("spliced", name)
open("README.md", "w").write(readme)
