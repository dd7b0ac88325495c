# A shaped combat reward: score + dealt * (hit points the player's units dealt this step)
# - taken * (hit points they took), read from pysc2's score_by_vital (the real game fills it too).
# The defaults are DefeatRoaches' own exchange rate: a roach's 145 HP = its +10, a marine's 45 HP
# = its -1. The benchmarks always report the game's score, never this reward.
_target_: sc2hrl.envs.rewards.combat
_partial_: true
dealt: 0.06897   # 10 / 145
taken: 0.02222   # 1 / 45
