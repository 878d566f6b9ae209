# The trolleys of one camera frame (perception, frame base_link) or the executive's tracks
# (frame map). header.stamp is the camera frame's time.
std_msgs/Header header
Trolley[] trolleys
