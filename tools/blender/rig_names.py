# SPDX-License-Identifier: MIT
"""Joint names the Blender tests rename CMU skeletons to (no Blender needed to import this)."""

# The CMU ASF bones a Mixamo rig has, by their Mixamo names (make_scene_files.py adds "mixamorig:");
# the others keep their ASF name after the prefix.
MIXAMO = {
    "root": "Hips", "lowerback": "Spine", "upperback": "Spine1", "thorax": "Spine2", "lowerneck": "Neck",
    "head": "Head",
    "lclavicle": "LeftShoulder", "lhumerus": "LeftArm", "lradius": "LeftForeArm", "lwrist": "LeftHand",
    "lthumb": "LeftHandThumb1", "lfingers": "LeftHandIndex1",
    "rclavicle": "RightShoulder", "rhumerus": "RightArm", "rradius": "RightForeArm", "rwrist": "RightHand",
    "rthumb": "RightHandThumb1", "rfingers": "RightHandIndex1",
    "lfemur": "LeftUpLeg", "ltibia": "LeftLeg", "lfoot": "LeftFoot", "ltoes": "LeftToeBase",
    "rfemur": "RightUpLeg", "rtibia": "RightLeg", "rfoot": "RightFoot", "rtoes": "RightToeBase",
}

# The feature joints (mocapseg's default 14).
FEATURE_JOINTS = ["lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head", "rhumerus", "rradius",
                  "lhumerus", "lradius", "rfemur", "rtibia", "lfemur", "ltibia"]
