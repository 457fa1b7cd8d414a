# expect: STL file corrupt_hull.stl: facet 0: bad vertex line
# line: 7
modules:
  hull:
    exec: floe-hull
    geometry: stl
    stl: {file: corrupt_hull.stl, units: m}
    speed_knots: 3.0
exchanges: []
time:
  dt: 0.01
  steps: 10
