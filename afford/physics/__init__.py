"""Physics: the scene's world in MuJoCo, grasps held by contact alone (docs/physics.md)."""
