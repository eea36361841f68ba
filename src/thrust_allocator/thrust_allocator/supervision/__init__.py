"""The thrusters watched: announced failures and deratings, faults seen, plans not delivered."""
