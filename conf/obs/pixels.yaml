# The paper's observation: 128x128 body-curvature image (rho = 5 px/cm) + the vector.
mode: pixels
size: 128
rho: 5.0
filler: numba                 # numba (scanline, exact mirror symmetry) | opencv (cv2.fillPoly)
