# BAD: YAML, but a list rather than a mapping
- schema: dragline-rig/1
- gravity: 9.80665
