x: 0.0
y: 1.0
steps: 3
sleep: 0.0
fail_on: []
nan_on: []
bad_on: []
