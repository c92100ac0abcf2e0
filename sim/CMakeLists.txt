# sim/: see README.md in this folder; code lands with its issue.
