#!/usr/bin/env python3
# sync-readme-usage.py - copy `build/shearwarp --help` into the README usage
# block (tests/test_cli.c checks the two are the same). Run from the top.
import subprocess,re
help=subprocess.run(['./build/shearwarp','--help'],capture_output=True,text=True).stdout
p='README.md'
s=open(p).read()
marker='This is the output of `shearwarp --help`:\n\n```\n'
i=s.index(marker)+len(marker)
j=s.index('```\n',i)
s=s[:i]+help+s[j:]
open(p,'w').write(s)
