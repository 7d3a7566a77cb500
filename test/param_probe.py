"""TEST-ONLY: print the use_sim_time parameter of the named nodes as one JSON line."""
import json
import sys

import rclpy
from rcl_interfaces.srv import GetParameters


def main(names):
    rclpy.init()
    node = rclpy.create_node('param_probe')
    out = {}
    for name in names:
        client = node.create_client(GetParameters, f'/{name}/get_parameters')
        if not client.wait_for_service(timeout_sec=30.0):
            out[name] = None
            continue
        future = client.call_async(GetParameters.Request(names=['use_sim_time']))
        rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
        out[name] = future.result().values[0].bool_value if future.result() else None
    print('USE_SIM_TIME ' + json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    main(sys.argv[1:])
