header:
  stamp:
    sec: 1
    nanosec: 2
  frame_id: odom
child_frame_id: base_link
pose:
  pose:
    position:
      x: 0.0
---
