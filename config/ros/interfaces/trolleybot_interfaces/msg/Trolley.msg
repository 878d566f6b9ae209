# One luggage trolley: a detection of one frame (perception) or a track (mission executive).
# Frames and the trolley frame are DESIGN.md section 4's: x forward along the trolley's length,
# origin at the trolley's centre on the floor.

uint8 METHOD_UMCP = 0         # the network's keypoints and yaw through the keypoint geometry
uint8 METHOD_EPNP = 1         # EPnP on the visible keypoints
uint8 METHOD_REAR_PLANE = 2   # the pose refined on the rear plane from depth
uint8 METHOD_REAR_PLANE_CUE = 3  # the rear plane fitted where the executive expects its target,
                                 # with no detection (docking, close in); last in its array

uint32 track_id               # the executive's track; 0 for a detection of one frame
# Pose of the trolley frame in the header's frame (of the TrolleyArray that carries it). The
# covariance (row-major over x, y, z, roll, pitch, yaw) holds x, y and yaw; z, roll and pitch,
# fixed by the floor, are 0 with a variance of 0.
geometry_msgs/PoseWithCovariance pose
float32 score                 # detector confidence, 0..1
uint8 method                  # METHOD_*
uint8 keypoints_used          # keypoints the pose was solved from, 0..6

# Rear-plane refinement from depth
bool rear_tried               # the trolley was within the refinement's range
bool rear_used                # its plane replaced the keypoint pose
bool rear_lateral_from_plane  # the lateral position came from the panel's edges too
float32 rear_inlier_ratio     # of the depth points on the predicted panel, 0..1
string rear_reason            # why the plane was refused, one of a fixed set of phrases
                              # (perception/percept_wire.py REAR_REASONS); empty when used or not tried
