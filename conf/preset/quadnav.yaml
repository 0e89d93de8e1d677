# @package _global_
# preset=quadnav (default): every option at its own default, quadnav's additions on.
