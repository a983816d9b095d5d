# BAD: YAML, but a single string rather than a mapping
dragline rig, see reference-rig.yaml
