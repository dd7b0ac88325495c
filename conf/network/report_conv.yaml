# The report's minigame network (FACTS section 1); softmax_output reproduces its flaw.
_target_: sc2hrl.networks.ReportConvNet
dropout: 0.5
softmax_output: false
