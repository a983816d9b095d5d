# BAD: not YAML at all (an INI-style file with an unclosed quote)
[rig]
name = "seed paper
mass = 5.497523
	broken: [1, 2
