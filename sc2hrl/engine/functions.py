"""The pysc2 function ids this project calls, by name, read from pysc2's own table.

One definition of every id the engine validates and carries out and the env layer issues, so no
module spells a number (``FUNCTIONS.Move_screen.id`` is 331 in pysc2 4.0.0).
"""

from __future__ import annotations

from pysc2.lib.actions import FUNCTIONS


def function_id(name: str) -> int:
    """The id of pysc2 function ``name`` (``KeyError`` naming it when pysc2 has none)."""
    return int(FUNCTIONS[name].id)


NO_OP, MOVE_CAMERA = function_id("no_op"), function_id("move_camera")
SELECT_POINT, SELECT_RECT = function_id("select_point"), function_id("select_rect")
SELECT_CONTROL_GROUP, SELECT_UNIT = function_id("select_control_group"), function_id("select_unit")
SELECT_IDLE_WORKER, SELECT_ARMY = function_id("select_idle_worker"), function_id("select_army")
ATTACK_SCREEN, ATTACK_MINIMAP = function_id("Attack_screen"), function_id("Attack_minimap")
MOVE_SCREEN, MOVE_MINIMAP = function_id("Move_screen"), function_id("Move_minimap")
PATROL_SCREEN, PATROL_MINIMAP = function_id("Patrol_screen"), function_id("Patrol_minimap")
SMART_SCREEN, SMART_MINIMAP = function_id("Smart_screen"), function_id("Smart_minimap")
HOLD_QUICK, STOP_QUICK = function_id("HoldPosition_quick"), function_id("Stop_quick")

# always available (pysc2's available_actions, FACTS section 3)
ALWAYS = (NO_OP, MOVE_CAMERA, SELECT_POINT, SELECT_RECT, SELECT_CONTROL_GROUP)
# the commands of a selected army unit
UNIT_COMMANDS = (ATTACK_SCREEN, ATTACK_MINIMAP, HOLD_QUICK, MOVE_SCREEN, MOVE_MINIMAP, PATROL_SCREEN,
                 PATROL_MINIMAP, SMART_SCREEN, SMART_MINIMAP, STOP_QUICK)
# the screen functions an action space of the env layer clicks with, by name
SCREEN_FUNCTIONS = {"Move_screen": MOVE_SCREEN, "Attack_screen": ATTACK_SCREEN}

# the economy's (pysc2's general ids, as the game lists them with hide_specific_actions)
HARVEST_GATHER_SCREEN, HARVEST_RETURN_QUICK = function_id("Harvest_Gather_screen"), function_id("Harvest_Return_quick")
BUILD_COMMAND_CENTER_SCREEN = function_id("Build_CommandCenter_screen")
BUILD_SUPPLY_DEPOT_SCREEN = function_id("Build_SupplyDepot_screen")
BUILD_BARRACKS_SCREEN, BUILD_REFINERY_SCREEN = function_id("Build_Barracks_screen"), function_id("Build_Refinery_screen")
TRAIN_SCV_QUICK, TRAIN_MARINE_QUICK = function_id("Train_SCV_quick"), function_id("Train_Marine_quick")
RALLY_WORKERS_SCREEN = function_id("Rally_Workers_screen")
