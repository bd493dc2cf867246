"""Replace the generated blocks of README.md and docs/*.md from the output of studies/tables.py.

    python studies/tables.py > out/tables.md && python studies/splice.py out/tables.md [FILE ...]

FILE: the documents to splice into (default README.md and docs/*.md). A document marks each
generated block with <!-- gen:NAME --> ... <!-- /gen:NAME -->; NAME is a section of tables.py's
output (<!-- NAME --> headers). Blocks without a marker are left alone.
"""
import glob
import re
import sys

src = open(sys.argv[1]).read()
parts = {}
for m in re.finditer(r"<!-- (\w+) -->\n(.*?)(?=\n<!-- \w+ -->|\Z)", src, re.S):
    parts[m.group(1)] = m.group(2).strip("\n")

targets = sys.argv[2:] or ["README.md"] + sorted(glob.glob("docs/*.md"))
for target in targets:
    text = open(target).read()
    for name, body in parts.items():
        pat = re.compile(rf"(<!-- gen:{name} -->\n)(.*?)(<!-- /gen:{name} -->)", re.S)
        if pat.search(text):
            text = pat.sub(lambda m: m.group(1) + body + "\n" + m.group(3), text)
            print("spliced", name, "into", target)
    open(target, "w").write(text)
