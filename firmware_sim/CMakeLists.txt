# placeholder until the ECU lands
