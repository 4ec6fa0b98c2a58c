"""CobotGear: reproduce and study potential-field collision avoidance for a UR10.

Reference implementation of Heredia et al., "CobotGear: Interaction with Collaborative
Robots using Wearable Optical Motion Capturing Systems" (Skoltech).
"""

__version__ = "0.1.0"
