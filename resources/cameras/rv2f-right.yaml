%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 2.7712812921102039e+02, 0., 160., 0., 2.7712812921102039e+02,
       120., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
rotation_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 0., -1., 0., 1., 0. ]
translation_vector: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -2.9999999999999999e-01, 1.4999999999999999e-01,
       1.2000000000000000e+00 ]
image_width: 320
image_height: 240
