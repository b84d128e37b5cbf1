# Outlines of paper-2link.urdf: irregular links like the paper's Fig. 6.
# Each link's outline is in its own frame (x along the link, y to its left, metres, y up);
# they replace the stand-in boxes of the URDF. See models/README.md, "Outline files".
links:
  # Frame at the free end Q0; the hinge to link2 is at (0.16, 0).
  link1:
    # From the knob's lower neck: a concave scoop under the bar, the rounded hinge end
    # (radius 2 cm about the hinge), a bump on top, and the round knob (radius 2.8 cm about
    # (0.01, 0)) back to the start.
    - path: >-
        M 0.0296 -0.0196
        L 0.06 -0.02
        C 0.075 -0.02 0.08 -0.008 0.095 -0.008
        C 0.11 -0.008 0.115 -0.02 0.13 -0.02
        L 0.16 -0.02
        A 0.02 0.02 0 0 1 0.16 0.02
        L 0.12 0.02
        C 0.11 0.02 0.105 0.036 0.085 0.036
        C 0.065 0.036 0.06 0.02 0.05 0.02
        L 0.0296 0.0196
        A 0.028 0.028 0 1 1 0.0296 -0.0196
        Z
  # Frame at the hinge.
  link2:
    # From the knuckle's lower neck: the underside bending down into a hook with a rounded
    # tip, the outer side back up, a bite-shaped notch (radius 1.2 cm) in the top edge, and
    # the knuckle (radius 2.4 cm about the hinge) back to the start.
    - path: >-
        M 0.0179 -0.016
        L 0.10 -0.016
        C 0.115 -0.016 0.125 -0.025 0.13 -0.04
        C 0.133 -0.05 0.145 -0.052 0.148 -0.042
        C 0.152 -0.03 0.15 0.0 0.135 0.016
        L 0.09 0.016
        A 0.012 0.012 0 0 0 0.066 0.016
        L 0.0179 0.016
        A 0.024 0.024 0 1 1 0.0179 -0.016
        Z
tolerance: 0.0001   # flattening tolerance of the paths: 0.1 mm
