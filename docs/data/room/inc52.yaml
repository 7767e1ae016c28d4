domain: {name: incapacitated, assemblies: 2, seed: 100}
