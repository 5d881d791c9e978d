# hw/: devices (camera, drive) behind interfaces, the wheelchair driver and the simulator.
# May use nav/core only.
