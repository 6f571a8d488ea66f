duration: 5
ik:
  bimanual: yes please
