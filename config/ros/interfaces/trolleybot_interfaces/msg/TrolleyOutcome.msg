# What became of one trolley the mission went for.
uint32 track_id
string outcome                # "delivered", "failed" or "skipped"
string reason                 # why, in words (empty when delivered)
geometry_msgs/Pose2D delivered_at   # the slot's pose in map, when delivered
