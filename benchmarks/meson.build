# benchmarks
subdir('geostatic') # geostatic methods: damped vs implicit vs k0
