# placeholder until the DBC lands
