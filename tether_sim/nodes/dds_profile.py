"""Which network interfaces the suite's DDS traffic may use: loopback and shared memory only,
unless a bench that spans machines opts in to one interface more, by name.

Fast DDS binds its sockets to every interface by default (measured: UDP on 0.0.0.0 and on the
machine's external address while a launch ran, even with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST,
for which rmw_fastrtps adds a UDP transport of its own). So every process of the suite loads the
Fast DDS XML profile ``profile_xml`` writes (FASTDDS_DEFAULT_PROFILES_FILE) with
ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, which makes rmw_fastrtps apply the profile as it
is: shared memory plus UDPv4 allowed on 127.0.0.1 only; discovery by unicast to and from
127.0.0.1 (no multicast socket at all).

With an interface (``tether launch --interface NAME``, or TETHER_DDS_INTERFACE=NAME for a node
started by hand), UDP is allowed on that interface too and discovery is Fast DDS's default
multicast on the allowed interfaces, so nodes on other machines of that network find the run
and can send to it (docs/interfaces.md#network).
"""
from __future__ import annotations

import hashlib
import html
import ipaddress
import os
import socket
import tempfile
from pathlib import Path

ENV_INTERFACE = 'TETHER_DDS_INTERFACE'
PROFILE_ENV = 'FASTDDS_DEFAULT_PROFILES_FILE'
RANGE_ENV = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
LOOPBACK = '127.0.0.1'
MAX_PEERS = 64   # participants per domain that unicast discovery reaches (a launch has about five)

_LOOPBACK_DISCOVERY = f'''
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>{LOOPBACK}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>{LOOPBACK}</address></udpv4></locator>
          </initialPeersList>
        </builtin>'''


def profile_xml(interface: str | None = None) -> str:
    """The participant profile: loopback only, or loopback and ``interface`` (a name such as
    eth0, or an IPv4 address of this machine)."""
    if interface is not None:
        check_interface(interface)
    allowed = [LOOPBACK] + ([interface] if interface else [])
    # html.escape, not xml.sax.saxutils.quoteattr: that imports urllib.request and http.client,
    # 30 ms at the start of every process of the suite
    allow = ''.join(f'\n            <interface name="{html.escape(a, quote=True)}"/>' for a in allowed)
    return f'''<?xml version="1.0" encoding="UTF-8"?>
<!-- tether_testbed: DDS on {' and '.join(allowed)} and shared memory only (tether_sim/nodes/dds_profile.py) -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tether_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tether_udp</transport_id>
        <type>UDPv4</type>
        <interfaces>
          <allowlist>{allow}
          </allowlist>
        </interfaces>
        <maxInitialPeersRange>{MAX_PEERS}</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="tether_testbed" is_default_profile="true">
      <rtps>{'' if interface else _LOOPBACK_DISCOVERY}
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tether_shm</transport_id>
          <transport_id>tether_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
'''


def check_interface(name: str) -> str:
    """``name`` if it is a network interface of this machine or an IPv4 address, else ValueError."""
    try:
        ipaddress.IPv4Address(name)
        return name
    except ValueError:
        pass
    names = sorted(n for _, n in socket.if_nameindex())
    if name not in names:
        raise ValueError(f'network interface {name!r} is not one of this machine\'s ({", ".join(names)}) '
                         f'nor an IPv4 address')
    return name


def profile_path(interface: str | None = None) -> Path:
    """The profile as a file, written once per content (named by its hash) in the temp dir."""
    text = profile_xml(interface)
    path = Path(tempfile.gettempdir()) / f'tether_dds_{hashlib.sha256(text.encode()).hexdigest()[:16]}.xml'
    if not path.exists() or path.read_text() != text:
        tmp = path.with_suffix(f'.{os.getpid()}.tmp')
        tmp.write_text(text)
        tmp.replace(path)   # atomic: a node starting meanwhile never reads half a file
    return path


def dds_env(interface: str | None = None) -> dict[str, str]:
    """The environment variables that make a process use the profile."""
    env = {PROFILE_ENV: str(profile_path(interface)), RANGE_ENV: 'SYSTEM_DEFAULT'}
    if interface:
        env[ENV_INTERFACE] = interface
    return env


def use_in_this_process() -> None:
    """Call before rclpy.init: this process's DDS stays on loopback (or on TETHER_DDS_INTERFACE
    too), unless its environment already names a profile of its own (FASTDDS_DEFAULT_PROFILES_FILE),
    which is then the user's explicit choice and is left alone."""
    if PROFILE_ENV in os.environ:
        return
    os.environ.update(dds_env(os.environ.get(ENV_INTERFACE) or None))
