# The markers seen in one camera frame (or one sample of the eq. 5-6 model in the simulator's ideal mode).
# header.stamp: time of the image (the pose it was rendered from); header.frame_id: the camera frame, at the drone's
# (x, y) and the camera height, looking along the heading (range and bearing are horizontal, so they do not depend on
# the axis convention of that frame).
Header header
MarkerObservation[] observations
