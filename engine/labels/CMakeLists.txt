# engine/labels: a semantic label per point (floor, ceiling, wall, pillar, clutter) from the
# planes of engine/segment and geometric rules, and its score against a labelled reference.
# Eigen, the spatial core and segment only.
traverse_engine_module(traverse_labels
  SOURCES
    PointLabels.cpp
    LabelScore.cpp
  DEPS traverse_core traverse_spatial traverse_segment)
