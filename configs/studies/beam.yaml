# Error against run time for the cantilever (issue 5): PD-only and PD-FEM at dx = 0.5, 0.25,
# 0.125 mm, explicit FEM; PD-FEM also with the implicit FEM at dx = 0.25 mm, with the
# projection force mapping (mapping: projection) at dx = 0.25 and 0.5 mm, and with the embedded
# zone 2 delta deep (6 layers) at all three dx.
#   /usr/bin/python3 tools/study.py configs/studies/beam.yaml --out /tmp/study_beam
# Reference: the converged 3D answer (implicit FEM, extrapolated; docs/fem.md).
name: beam
floe: build-cpl/bin/floe
reference: {value: -8.476e-5, label: "implicit FEM 32x8x8 / 48x12x12 extrapolated"}
key: tip_deflection_m
x: wall_s
variations:
  - name: "PD dx=0.5mm"
    group: PD-only
    scene: configs/studies/beam_pd.yaml
    set:
      - "modules.pd.dx=0.0005"
      - "modules.pd.body_force=[{min: [0.0075, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -3.2e+08]}]"
      - "modules.pd.probe={min: [0.0075, 0.0007, 0.0007], max: [8.0e-3, 0.0013, 0.0013], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.regions=[{min: [-0.0015, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.pd.boundary=[{min: [-0.0015, 0, 0], max: [0, 2.0e-3, 2.0e-3], type: fixed}]"
  - name: "PD dx=0.25mm"
    group: PD-only
    scene: configs/studies/beam_pd.yaml
    set:
      - "modules.pd.dx=0.00025"
      - "modules.pd.body_force=[{min: [0.00775, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -6.4e+08]}]"
      - "modules.pd.probe={min: [0.00775, 0.00085, 0.00085], max: [8.0e-3, 0.00115, 0.00115], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.regions=[{min: [-0.00075, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.pd.boundary=[{min: [-0.00075, 0, 0], max: [0, 2.0e-3, 2.0e-3], type: fixed}]"
  - name: "PD dx=0.125mm"
    group: PD-only
    scene: configs/studies/beam_pd.yaml
    set:
      - "modules.pd.dx=0.000125"
      - "modules.pd.body_force=[{min: [0.007875, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -1.28e+09]}]"
      - "modules.pd.probe={min: [0.007875, 0.000925, 0.000925], max: [8.0e-3, 0.001075, 0.001075], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.regions=[{min: [-0.000375, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.pd.boundary=[{min: [-0.000375, 0, 0], max: [0, 2.0e-3, 2.0e-3], type: fixed}]"
  - name: "PD-FEM dx=0.5mm"
    group: PD-FEM
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.dx=0.0005"
      - "modules.pd.body_force=[{min: [0.0075, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -3.2e+08]}]"
      - "modules.pd.probe={min: [0.0075, 0.0007, 0.0007], max: [8.0e-3, 0.0013, 0.0013], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.0025, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.002, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  - name: "PD-FEM dx=0.25mm"
    group: PD-FEM
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.dx=0.00025"
      - "modules.pd.body_force=[{min: [0.00775, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -6.4e+08]}]"
      - "modules.pd.probe={min: [0.00775, 0.00085, 0.00085], max: [8.0e-3, 0.00115, 0.00115], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.00325, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.003, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  - name: "PD-FEM dx=0.125mm"
    group: PD-FEM
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.dx=0.000125"
      - "modules.pd.body_force=[{min: [0.007875, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -1.28e+09]}]"
      - "modules.pd.probe={min: [0.007875, 0.000925, 0.000925], max: [8.0e-3, 0.001075, 0.001075], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.003625, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.003, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  - name: "PD-FEM dx=0.25mm implicit"
    group: PD-FEM implicit FEM
    scene: configs/beam_pdfem.yaml
    set: ["modules.fem.exec=floe-fem-implicit"]
  - name: "PD-FEM dx=0.25mm projection"
    group: PD-FEM projection
    scene: configs/beam_pdfem.yaml
    set: ["exchanges.1.mapping=projection"]
  - name: "PD-FEM dx=0.5mm projection"
    group: PD-FEM projection
    scene: configs/beam_pdfem.yaml
    set:
      - "exchanges.1.mapping=projection"
      - "modules.pd.dx=0.0005"
      - "modules.pd.body_force=[{min: [0.0075, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -3.2e+08]}]"
      - "modules.pd.probe={min: [0.0075, 0.0007, 0.0007], max: [8.0e-3, 0.0013, 0.0013], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.0025, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.002, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  # The embedded zone 2 delta deep (6 layers) instead of delta (3): the real particles' surface
  # correction then sees no artificial back face of the zone (docs/coupling.md). dx = 0.5 mm is
  # the coarse case of tests/unit/coupling.
  - name: "PD-FEM dx=0.5mm 6 layers"
    group: PD-FEM embedded 2 delta deep
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.dx=0.0005"
      - "modules.pd.body_force=[{min: [0.0075, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -3.2e+08]}]"
      - "modules.pd.probe={min: [0.0075, 0.0007, 0.0007], max: [8.0e-3, 0.0013, 0.0013], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.001, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  - name: "PD-FEM dx=0.25mm 6 layers"
    group: PD-FEM embedded 2 delta deep
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.embedded=[{min: [0.0025, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.002, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
  - name: "PD-FEM dx=0.125mm 6 layers"
    group: PD-FEM embedded 2 delta deep
    scene: configs/beam_pdfem.yaml
    set:
      - "modules.pd.dx=0.000125"
      - "modules.pd.body_force=[{min: [0.007875, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -1.28e+09]}]"
      - "modules.pd.probe={min: [0.007875, 0.000925, 0.000925], max: [8.0e-3, 0.001075, 0.001075], component: z, extrapolate_x: 8.0e-3}"
      - "modules.pd.embedded=[{min: [0.00325, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]"
      - "modules.fem.interface={box: {min: [0.003, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}"
