# physics
