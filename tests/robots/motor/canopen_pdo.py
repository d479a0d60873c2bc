"""The PDO layout of our drives (robots/motor/README.md), set by SDO through python canopen's
PDO module as a CiA 301 master would: TPDO1 statusword + velocity actual and TPDO2 position
actual on every SYNC, RPDO1 controlword + target velocity, event-driven."""


def map_drive_pdos(node):
    node.tpdo.read()
    node.rpdo.read()
    node.tpdo[1].clear()
    node.tpdo[1].add_variable(0x6041)
    node.tpdo[1].add_variable(0x606C)
    node.tpdo[1].trans_type = 1
    node.tpdo[1].enabled = True
    node.tpdo[2].clear()
    node.tpdo[2].add_variable(0x6064)
    node.tpdo[2].trans_type = 1
    node.tpdo[2].enabled = True
    node.tpdo.save()
    node.rpdo[1].clear()
    node.rpdo[1].add_variable(0x6040)
    node.rpdo[1].add_variable(0x60FF)
    node.rpdo[1].trans_type = 255
    node.rpdo[1].enabled = True
    node.rpdo.save()
