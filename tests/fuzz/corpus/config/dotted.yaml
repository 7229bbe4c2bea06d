robot.speed: 1e-1
sensor.beams: -3
seed: 18446744073709551615
