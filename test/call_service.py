"""TEST-ONLY: call one std_srvs/Trigger service, print ``SERVICE_RESULT {json}``."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rclpy  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402


def main(name: str) -> int:
    with rclpy.init():
        node = rclpy.create_node('call_service')
        client = node.create_client(Trigger, name)
        if not client.wait_for_service(timeout_sec=20.0):
            print(f'SERVICE_MISSING {name}', flush=True)
            return 1
        future = client.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(node, future, timeout_sec=20.0)
        res = future.result()
        print('SERVICE_RESULT', json.dumps({'success': res.success, 'message': res.message}), flush=True)
        node.destroy_node()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
