"""Fails when a C++ or JavaScript source line of the repository is longer than 120 characters
(.clang-format's ColumnLimit; `clang-format -i --lines=N:N FILE` rewraps one). Run by ctest
(style.line_length) from the repository root."""
import pathlib
import subprocess
import sys

LIMIT = 120
files = subprocess.run(["git", "ls-files", "*.cpp", "*.hpp", "*.js", "*.cpp.in"], capture_output=True, text=True,
                       check=True).stdout.split()
long_lines = []
for name in files:
    for number, line in enumerate(pathlib.Path(name).read_text(encoding="utf-8").split("\n"), start=1):
        if len(line) > LIMIT:
            long_lines.append(f"{name}:{number}: {len(line)} characters")
if long_lines:
    print(f"lines over {LIMIT} characters:\n  " + "\n  ".join(long_lines))
    sys.exit(1)
print(f"{len(files)} files, every line within {LIMIT} characters")
