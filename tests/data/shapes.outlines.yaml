# Outlines for shapes.urdf, in each link's frame (x, y), metres.
links:
  base:
    # A bar with a V notch in its upper edge (non-convex).
    - polygon: [[0, -0.02], [0.12, -0.02], [0.12, 0.02], [0.07, 0.02], [0.06, 0.008],
                [0.05, 0.02], [0, 0.02]]
    # A round knob at the free end.
    - circle: {center: [0, 0], radius: 0.025}
  arm:
    # A bar with a rounded tip (arc) and a shallow dip (quadratic Bézier) in its upper edge.
    - path: "M 0 -0.012 L 0.09 -0.012 A 0.012 0.012 0 0 1 0.09 0.012 L 0.04 0.012 Q 0.03 0.002 0.02 0.012 L 0 0.012 Z"
tolerance: 0.0002
