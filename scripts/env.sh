# Source me (bash or zsh): a shell with the workspace venv, the ROS 2 prefix
# paths and the built workspace in place.
#
#   source scripts/env.sh
#
# Then `colcon build`, `ros2 run ...` (with ros2cli), the nodes, pytest and the
# scripts in scripts/ all work. Run scripts/bootstrap.sh first on a new machine.
if [ -n "${BASH_SOURCE:-}" ]; then _marine_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
else _marine_root="$(cd "$(dirname "$0")/.." && pwd)"; fi
if [ ! -x "$_marine_root/.venv/bin/python" ]; then
  echo "env.sh: no .venv in $_marine_root; run scripts/bootstrap.sh first" >&2
else
  . "$_marine_root/.venv/bin/activate"
  case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;; esac
  case ":${CMAKE_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;; esac
  export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
  if [ -f "$_marine_root/install/setup.bash" ] && [ -n "${BASH_VERSION:-}" ]; then
    . "$_marine_root/install/setup.bash"
  elif [ -f "$_marine_root/install/setup.zsh" ] && [ -n "${ZSH_VERSION:-}" ]; then
    . "$_marine_root/install/setup.zsh"
  fi
fi
unset _marine_root
