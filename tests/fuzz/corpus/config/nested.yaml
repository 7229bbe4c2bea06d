robot:
  speed: 0.25
sensor:
  beams: 16
net: {units: 8}
seed: 7
lockstep: true
train:
  mode: improved
